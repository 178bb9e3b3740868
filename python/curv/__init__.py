"""curv: robust statistical curvature estimation on discretized surfaces.

Kalogerakis et al.'s M-estimator (SGP 2007) and the baselines it is compared with, on triangle
meshes and point clouds, with numpy arrays in and out::

    import curv
    s = curv.read("examples/fandisk.off")
    c = curv.estimate(s)                      # or curv.estimate(V, F)
    print(c.k1.mean(), curv.status_names[c.status[0]])
    d1, d2, k1, k2 = curv.principal_curvature(V, F)   # shaped as igl.principal_curvature

The keyword options of estimate, segment, render and generate are the flags of the `curv`
command with '-' written '_' (``--region-scale 4`` is ``region_scale=4``); each function's
docstring lists them with their defaults. The library's work runs without the GIL.
"""

import os as _os

import numpy as _np

from . import _curv
from ._curv import (
    CurvError,
    Curvature,
    Generated,
    InputError,
    InternalError,
    OutputError,
    Surface,
    Truth,
    UsageError,
    __version__,
    evaluate,
    methods,
    status_names,
)

__all__ = [
    "CurvError", "InputError", "UsageError", "OutputError", "InternalError", "Surface",
    "Curvature", "Truth", "Generated", "Image", "read", "estimate", "principal_curvature",
    "segment", "render", "generate", "evaluate", "methods", "status_names", "__version__",
]


def read(path, *, keep_orientation=False):
    """Reads a mesh (OFF, OBJ, PLY, STL) or point cloud (PLY, XYZ): a str or os.PathLike path.
    Where adjacent faces traverse their shared edge the same way, each edge-connected component
    is oriented consistently (a closed one outward), and a point cloud's given normals that point
    against their neighbours' are reversed, as the `curv` command reads it, unless
    keep_orientation (the command's --keep-orientation). Raises InputError for a missing,
    unreadable or malformed file."""
    return _curv._read(_os.fspath(path), keep_orientation)


class _Bar:
    """progress=True: a tqdm bar where tqdm is installed, else nothing."""

    def __init__(self, label):
        try:
            from tqdm import tqdm
        except ImportError:
            self._bar = None
            return
        self._bar = tqdm(total=1000, desc=label, unit="", bar_format="{l_bar}{bar}| {elapsed}")

    def __call__(self, fraction):
        if self._bar is not None:
            done = min(1000, int(round(1000 * fraction)))
            if done > self._bar.n:
                self._bar.update(done - self._bar.n)

    def close(self):
        if self._bar is not None:
            self(1.0)
            self._bar.close()


def _with_progress(progress, label, call):
    if progress is True:
        bar = _Bar(label)
        try:
            return call(bar)
        finally:
            bar.close()
    if progress is False:
        progress = None
    if progress is not None and not callable(progress):
        raise TypeError("progress: expected None, True or a callable f(fraction)")
    return call(progress)


def estimate(surface, F=None, *, method=_curv._default_method, derivatives=False, progress=None,
             **options):
    def call(cb):
        return _curv._estimate(surface, F, method, derivatives, cb, options)
    return _with_progress(progress, "estimate " + str(method), call)


estimate.__doc__ = f"""Curvature at every vertex (or point) of a surface.

surface: a curv.Surface, or V (n, 3) with F (m, 3) (F None: a point cloud).
method: one of curv.methods() (default {_curv._default_method}).
derivatives: also estimate the derivative tensor (Curvature.derivatives).
progress: None, True (a tqdm bar where installed) or a callable f(fraction in [0, 1]).
Returns a curv.Curvature (k1, k2, d1, d2, normals, derivatives, status, confidence).
Raises InputError for a bad surface, UsageError for bad options, TypeError for unknown ones.

Options (the flags of `curv estimate`):
{_curv._option_docs["estimate"]}"""


def principal_curvature(V, F, **options):
    """(d1, d2, k1, k2) of the mesh V, F, as igl.principal_curvature returns them: the directions
    of the larger and smaller curvature (n, 3), and the curvatures k1 >= k2 (n,). Keywords as
    curv.estimate's."""
    c = estimate(V, F, **options)
    return c.d1, c.d2, c.k1, c.k2


def segment(surface, F=None, *, method=None, curvature=None, progress=None, **options):
    def call(cb):
        return _curv._segment(surface, F, method, curvature, cb, options)
    return _with_progress(progress, "segment", call)


segment.__doc__ = f"""Regions of near-constant curvature (Lavoue, Dupont & Baskurt 2005 style).

surface: a curv.Surface mesh, or V, F.
method: the estimator of the curvature (default robust), or curvature: a curv.Curvature of this
mesh to use instead.
Returns an int32 array with one label per input face (0..regions-1), as `curv segment -o` writes.

Options (the flags of `curv segment`):
{_curv._option_docs["segment"]}"""


class Image(_np.ndarray):
    """An (H, W, 4) uint8 RGBA picture (rows top to bottom): a numpy array with save(path)."""

    def save(self, path):
        """Writes the image atomically in the format its extension names: .png, .jpg/.jpeg,
        .tif/.tiff or .exr (as `curv render -o`). Raises UsageError for another name or unless the
        image is (H, W, 4) uint8 (a float image is not rescaled behind your back), OutputError if
        it cannot be written."""
        if self.dtype != _np.uint8 or self.ndim != 3 or self.shape[2] != 4:
            raise UsageError(f"save: expected an (H, W, 4) uint8 image, not {self.shape} "
                             f"{self.dtype}")
        _curv._write_image(_os.fspath(path), _np.ascontiguousarray(self))


def render(surface, F=None, *, method="robust", progress=None, **options):
    def call(cb):
        out = _curv._render(surface, F, method, cb, options)
        if not isinstance(out, list):
            return out.view(Image)
        images = []
        for pixels, camera in out:
            image = pixels.view(Image)
            image.camera = camera
            images.append(image)
        return images
    return _with_progress(progress, "render " + str(method), call)


render.__doc__ = f"""A line drawing (contours, suggestive contours, ...) of a mesh, rendered
offscreen, as `curv render -o` draws it.

surface: a curv.Surface mesh, or V, F. method: the estimator of the curvature.
Returns a curv.Image ((H, W, 4) uint8 with save(path)); with views= (a sweep: one estimate for
every view), a list of them, each with a camera dict (eye, target, up, fov_y_degrees, width,
height, near, far, and the row-major 4x4 numpy arrays model_view and projection, as the command's
camera JSON).

Options (the flags of `curv render`):
{_curv._option_docs["render"]}"""


def generate(**options):
    return _curv._generate(options)


generate.__doc__ = f"""A tessellated analytic surface with its exact differential geometry.

Returns a curv.Generated: surface (a curv.Surface), truth (a curv.Truth: k1, k2, normals, d1,
d2, derivatives, derivatives_valid, interior) and regions (the true piece of each face).

Options (the flags of `curv generate`):
{_curv._option_docs["generate"]}"""


def __getattr__(name):
    # curv.batch (the module, callable as curv.batch(...)) is imported when first used, so that
    # `python3 -m curv.batch` runs it once and `import curv` does not import Dask.
    if name == "batch":
        import importlib

        return importlib.import_module(".batch", __name__)
    raise AttributeError(f"module 'curv' has no attribute {name!r}")
