#!/usr/bin/env python3
"""Estimate the curvature of a mesh with curv and plot a histogram of its mean curvature.

    PYTHONPATH=<build>/python python3 examples/python/curvature_histogram.py [MESH] [OUT.png]

MESH defaults to examples/fandisk.off and OUT.png to out/<mesh name>_curvature_histogram.png,
both in the repository. Prints one summary line; exits with code 2 when the mesh cannot be read
or the picture cannot be written. Needs numpy and matplotlib besides curv.
"""

import os
import sys
import tempfile
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")  # draw into files only: works without a display (CI, ssh)
import matplotlib.pyplot as plt  # noqa: E402 - must come after choosing the backend

import curv  # noqa: E402

# This file is <repo>/examples/python/curvature_histogram.py.
REPO = Path(__file__).resolve().parent.parent.parent


def write_png_atomically(figure, path):
    """Save into a temporary file beside `path`, then rename it over `path`: a reader never sees
    a half-written picture, and a failure leaves the old file (if any) untouched."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        figure.savefig(temporary, format="png", dpi=100)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def main(argv):
    mesh = Path(argv[1]) if len(argv) > 1 else REPO / "examples" / "fandisk.off"
    if len(argv) > 2:
        out = Path(argv[2])
    else:
        out = REPO / "out" / f"{mesh.stem}_curvature_histogram.png"
        out.parent.mkdir(parents=True, exist_ok=True)  # the default folder may not exist yet

    try:
        surface = curv.read(str(mesh))
        # The default robust estimator; progress=True draws a tqdm bar when tqdm is installed.
        k = curv.estimate(surface, progress=True)
    except (curv.InputError, OSError) as error:
        print(f"curvature_histogram: {error}", file=sys.stderr)
        return 2

    # Rows without an estimate (unreferenced or degenerate vertices) hold zeros: leave them out
    # rather than let them pile up in the bin at H = 0.
    H = k.mean[k.ok]
    share_ok = np.mean(np.asarray(k.status_names) == "ok")  # one status name per vertex
    print(f"{mesh.name}: {len(k)} vertices, mean |H| = {np.mean(np.abs(H)):.4g}, "
          f"{share_ok:.1%} of the statuses ok")

    # Sharp creases give a few huge |H|: show the 1st..99th percentile so the bulk stays visible.
    low, high = np.percentile(H, [1, 99])
    figure, axes = plt.subplots(figsize=(6.4, 4.0))
    axes.hist(H, bins=80, range=(low, high), color="#3b6ea8")
    axes.set_xlabel("mean curvature H = (k1 + k2) / 2")
    axes.set_ylabel("vertices")
    axes.set_title(f"{mesh.name}: {k.method} estimate, 1st-99th percentile of H")
    figure.tight_layout()
    try:
        write_png_atomically(figure, out)
    except OSError as error:
        print(f"curvature_histogram: cannot write {out}: {error}", file=sys.stderr)
        return 2
    finally:
        plt.close(figure)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
