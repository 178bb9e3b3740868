"""Bad input raises the curv exception the spec names, at every entry point, and never crashes
the interpreter: wrong shapes and dtypes, non-finite positions, face indices out of range,
empty arrays, unknown keywords, bad option values, missing and malformed files, unwritable
outputs."""

import os
import subprocess
import sys

import numpy as np
import pytest

import curv


def test_exception_hierarchy():
    assert issubclass(curv.CurvError, Exception)
    assert issubclass(curv.InputError, curv.CurvError) and issubclass(curv.InputError, ValueError)
    assert issubclass(curv.UsageError, curv.CurvError) and issubclass(curv.UsageError, ValueError)
    assert issubclass(curv.OutputError, curv.CurvError) and issubclass(curv.OutputError, OSError)
    assert issubclass(curv.InternalError, curv.CurvError)
    assert issubclass(curv.InternalError, RuntimeError)
    assert len({curv.InputError, curv.UsageError, curv.OutputError, curv.InternalError}) == 4


@pytest.fixture(scope="module")
def small(icosphere):
    """A closed 162-vertex sphere: every call on it is quick, so bad input is the only story."""
    return icosphere(2)


def with_value(V, row, col, value):
    V = V.copy()
    V[row, col] = value
    return V


def face_index(F, value):
    F = F.astype(np.int64)
    F[3, 1] = value
    return F


# name -> function (V, F) -> the (V, F) to pass. Each must raise InputError.
BAD_MESHES = {
    "V with 2 columns": lambda V, F: (V[:, :2], F),
    "V with 4 columns": lambda V, F: (np.column_stack([V, V[:, 0]]), F),
    "V one-dimensional": lambda V, F: (V.ravel(), F),
    "V three-dimensional": lambda V, F: (V[None], F),
    "V of strings": lambda V, F: (V.astype(str), F),
    "F with 4 columns": lambda V, F: (V, np.column_stack([F, F[:, 0]])),
    "F with 2 columns": lambda V, F: (V, F[:, :2]),
    "F of floats": lambda V, F: (V, F.astype(np.float64)),
    "NaN in V": lambda V, F: (with_value(V, 5, 1, np.nan), F),
    "inf in V": lambda V, F: (with_value(V, 7, 2, -np.inf), F),
    "face index == num_vertices": lambda V, F: (V, face_index(F, len(V))),
    "negative face index": lambda V, F: (V, face_index(F, -1)),
    # 2^32 + 1 becomes the valid index 1 if the int64 -> int32 conversion is unchecked.
    "face index beyond int32": lambda V, F: (V, face_index(F, 2 ** 32 + 1)),
    "empty V and F": lambda V, F: (np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32)),
    "no faces": lambda V, F: (V, np.zeros((0, 3), dtype=np.int32)),
}

ENTRY_POINTS = {
    "Surface.from_arrays": lambda V, F: curv.Surface.from_arrays(V, F),
    "estimate": lambda V, F: curv.estimate(V, F),
    "principal_curvature": lambda V, F: curv.principal_curvature(V, F),
    "segment": lambda V, F: curv.segment(V, F),
    "render": lambda V, F: curv.render(V, F, size="40x30"),
}


@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_bad_arrays_raise_input_error(small, case, entry):
    V, F = BAD_MESHES[case](*small)
    with pytest.raises(curv.InputError) as raised:
        ENTRY_POINTS[entry](V, F)
    assert isinstance(raised.value, ValueError)
    assert str(raised.value), "the error must say what is wrong"


@pytest.mark.parametrize("case", ["N with 2 columns", "N row missing", "NaN in N", "NaN in P",
                                  "empty cloud"])
def test_bad_point_clouds_raise_input_error(small, case):
    P = small[0]
    N = P.copy()
    if case == "N with 2 columns":
        N = N[:, :2]
    elif case == "N row missing":
        N = N[:-1]
    elif case == "NaN in N":
        N[4, 0] = np.nan
    elif case == "NaN in P":
        P = with_value(P, 4, 0, np.nan)
    else:
        P, N = np.zeros((0, 3)), None
    with pytest.raises(curv.InputError):
        curv.estimate(curv.Surface.from_arrays(P, N=N))


def test_accepted_dtypes_and_layouts_give_the_same_result(small):
    """Any float/int V and integer F dtype, C or Fortran order, strided views: one result.
    (A binding that ignores strides reads the wrong numbers without raising anything.)"""
    V, F = small
    reference = curv.estimate(V, F, method="rusinkiewicz").k1
    wide = np.zeros((len(V), 6))
    wide[:, ::2] = V
    variants = {
        "Fortran V": (np.asfortranarray(V), F),
        "strided V": (wide[:, ::2], F),
        "big-endian V": (V.astype(">f8"), F),
        "int64 F": (V, F.astype(np.int64)),
        "uint32 F": (V, F.astype(np.uint32)),
        "int16 F": (V, F.astype(np.int16)),
        "Fortran F": (V, np.asfortranarray(F)),
        "negative-stride F": (V, F[::-1].copy()[::-1]),
    }
    for name, (v, f) in variants.items():
        assert np.array_equal(curv.estimate(v, f, method="rusinkiewicz").k1, reference), name
    # float32 and int32 positions are the float64 positions they convert to exactly.
    V32 = V.astype(np.float32)
    assert np.array_equal(curv.estimate(V32, F, method="rusinkiewicz").k1,
                          curv.estimate(V32.astype(np.float64), F, method="rusinkiewicz").k1)
    Vi = np.round(V * 1000).astype(np.int32)
    assert np.array_equal(curv.estimate(Vi, F, method="rusinkiewicz").k1,
                          curv.estimate(Vi.astype(np.float64), F, method="rusinkiewicz").k1)


KEYWORD_CALLS = {
    "estimate": lambda V, F, **kw: curv.estimate(V, F, **kw),
    "principal_curvature": lambda V, F, **kw: curv.principal_curvature(V, F, **kw),
    "segment": lambda V, F, **kw: curv.segment(V, F, **kw),
    "render": lambda V, F, **kw: curv.render(V, F, **{"size": "40x30", **kw}),
    "generate": lambda V, F, **kw: curv.generate(**{"vertices": 100, **kw}),
}


@pytest.mark.parametrize("function", sorted(KEYWORD_CALLS))
@pytest.mark.parametrize("keyword", ["no_such_option", "region_scal"])
def test_unknown_keyword_is_type_error(small, function, keyword):
    with pytest.raises(TypeError):
        KEYWORD_CALLS[function](*small, **{keyword: 3})


# Values the CLI refuses with exit code 1 (usage error); the keywords must refuse them too.
BAD_OPTIONS = [
    ("estimate", {"threads": -1}),
    ("estimate", {"method": "nope"}),
    ("estimate", {"normals": "bogus"}),
    ("estimate", {"region_scale": -1}),
    ("estimate", {"region_scale": 0}),
    ("estimate", {"region_scale": "abc"}),
    ("estimate", {"max_iterations": 0}),
    ("estimate", {"method": "cubic", "rings": 0}),
    ("estimate", {"method": "normal-cycle", "derivatives": True}),
    ("principal_curvature", {"method": "nope"}),
    ("segment", {"clusters": 0}),
    ("segment", {"regions": -1}),  # 0 is the default: "by the threshold"
    ("segment", {"sharp_angle": 200}),
    ("segment", {"curvature_scale": 0}),
    ("segment", {"regions": 3, "merge_threshold": 0.1}),
    ("segment", {"method": "nope"}),
    ("segment", {"threads": -1}),
    ("render", {"size": "abc"}),
    ("render", {"view": "1"}),
    ("render", {"method": "nope"}),
    ("render", {"lines": "contours,nope"}),
    ("render", {"shade": "nope"}),
    ("render", {"feature_size": "abc"}),
    ("render", {"supersample": 0}),
    ("render", {"line_width": -1}),
    ("render", {"fov": 0}),
    ("generate", {"surface": "nope"}),
    ("generate", {"tessellation": "nope"}),
    ("generate", {"surface": "torus", "tessellation": "mixed"}),
    ("generate", {"vertices": 3}),
    ("generate", {"noise": -1}),
]


@pytest.mark.parametrize("function, options", BAD_OPTIONS,
                         ids=[f"{f}-{'-'.join(map(str, o.items()))}" for f, o in BAD_OPTIONS])
def test_bad_option_value_is_usage_error(small, function, options):
    with pytest.raises(curv.UsageError) as raised:
        KEYWORD_CALLS[function](*small, **options)
    assert isinstance(raised.value, ValueError)


def test_progress_of_another_type_is_refused(small):
    """progress is None, a callable or True; a string is neither (TypeError or UsageError)."""
    with pytest.raises((TypeError, curv.UsageError)):
        curv.estimate(*small, progress="yes")


def test_method_without_point_cloud_support_is_usage_error(small):
    """As the CLI: 'rusinkiewicz needs a triangle mesh' is exit code 1."""
    cloud = curv.Surface.from_arrays(small[0], N=small[0])
    for m in curv.methods():
        if not m["point_clouds"]:
            with pytest.raises(curv.UsageError):
                curv.estimate(cloud, method=m["name"])


def test_evaluate_with_mismatched_truth_is_usage_error(generated):
    torus, sphere = generated("torus", "regular"), generated("sphere", "regular")
    assert torus.surface.num_vertices != sphere.surface.num_vertices
    with pytest.raises(curv.UsageError):
        curv.evaluate(curv.estimate(torus.surface, method="rusinkiewicz"), sphere.truth)


def test_segment_with_curvature_of_another_mesh(small, fandisk):
    """The CLI refuses a curvature CSV with another row count (exit 2)."""
    other = curv.estimate(*small, method="rusinkiewicz")
    with pytest.raises((curv.InputError, curv.UsageError)):
        curv.segment(fandisk, curvature=other)


def test_segment_and_render_need_a_mesh(small):
    """As the CLI (exit code 2: 'a point cloud (no faces), but a mesh is required')."""
    cloud = curv.Surface.from_arrays(small[0], N=small[0])
    with pytest.raises(curv.InputError):
        curv.segment(cloud)
    with pytest.raises(curv.InputError):
        curv.render(cloud, size="40x30")


# Arguments of the wrong Python type. Each runs in a child interpreter, so that a crash (a null
# pointer taken for a missing object) fails its test instead of killing the suite.
WRONG_TYPES = {
    "evaluate(curvature, None)": "curv.evaluate(k, None)",
    "evaluate(None, truth)": "curv.evaluate(None, g.truth)",
    "evaluate(curvature, 'x')": "curv.evaluate(k, 'x')",
    "evaluate(truth, curvature)": "curv.evaluate(g.truth, k)",
    "segment(curvature='x')": "curv.segment(g.surface, curvature='x')",
    "segment(curvature=truth)": "curv.segment(g.surface, curvature=g.truth)",
    "estimate(None)": "curv.estimate(None)",
    "read(None)": "curv.read(None)",
}


@pytest.mark.parametrize("call", sorted(WRONG_TYPES))
def test_wrong_argument_type_is_type_error(call):
    code = ("import curv\n"
            "g = curv.generate(vertices=500)\n"
            "k = curv.estimate(g.surface, method='rusinkiewicz')\n"
            "try:\n"
            f"    {WRONG_TYPES[call]}\n"
            "except TypeError:\n"
            "    print('TypeError')\n"
            "except curv.InputError:\n"  # estimate(None): "V: expected a numeric array" is fair
            "    print('InputError')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, env=env, check=False)
    assert done.returncode == 0, (
        f"{call}: the interpreter died (exit code {done.returncode})" if done.returncode < 0
        else f"{call}: {done.stderr.strip().splitlines()[-1]}")
    expected = ("TypeError", "InputError") if call.startswith("estimate") else ("TypeError",)
    assert done.stdout.strip() in expected, f"{call}: {done.stdout!r}"


def test_read_accepts_path_objects(examples):
    """curv.read takes an os.PathLike as Image.save does (both are paths)."""
    path = examples / "fandisk.off"
    assert np.array_equal(curv.read(path).V, curv.read(str(path)).V)


def test_missing_file_is_input_error(tmp_path):
    path = tmp_path / "nowhere.off"
    with pytest.raises(curv.InputError) as raised:
        curv.read(str(path))
    assert str(path) in str(raised.value)
    assert isinstance(raised.value, ValueError)


def test_malformed_corpus_gives_the_readers_messages(source_dir):
    """Every file of tests/data/malformed raises InputError with the message that the C++ reader
    test expects (expected.tsv), not a crash or another exception."""
    corpus = source_dir / "tests" / "data" / "malformed"
    cases = [line.split("\t", 1) for line in (corpus / "expected.tsv").read_text().splitlines()
             if line and not line.startswith("#")]
    assert len(cases) > 50
    wrong = []
    for name, message in cases:
        path = str(corpus / name)
        try:
            curv.read(path)
        except curv.InputError as error:
            if message.replace("{file}", path) not in str(error):
                wrong.append(f"{name}: {error}")
        except Exception as error:  # noqa: BLE001 - the wrong type is what this reports
            wrong.append(f"{name}: {type(error).__name__}: {error}")
        else:
            wrong.append(f"{name}: no exception")
    assert not wrong, "\n".join(wrong)


def test_image_save_to_missing_folder_is_output_error(small, tmp_path):
    image = curv.render(*small, size="40x30")
    with pytest.raises(curv.OutputError) as raised:
        image.save(str(tmp_path / "no" / "such" / "folder" / "x.png"))
    assert isinstance(raised.value, OSError)
    folder = tmp_path / "folder.png"
    folder.mkdir()
    with pytest.raises(curv.OutputError):
        image.save(str(folder))  # a folder is not a file
    assert list(folder.iterdir()) == [], "a failed save must leave nothing behind"
    assert list(tmp_path.iterdir()) == [folder]
    image.save(str(tmp_path / "ok.png"))  # and the image is still usable
    assert (tmp_path / "ok.png").stat().st_size > 0


MAGIC = {".png": [b"\x89PNG\r\n\x1a\n"], ".jpg": [b"\xff\xd8\xff"], ".jpeg": [b"\xff\xd8\xff"],
         ".tif": [b"II*\x00", b"MM\x00*"], ".tiff": [b"II*\x00", b"MM\x00*"],
         ".exr": [b"\x76\x2f\x31\x01"]}


def test_image_save_writes_the_format_its_extension_names(small, tmp_path):
    """save chooses the format by extension as `curv render -o` does, and refuses another name
    (it wrote PNG bytes under any name)."""
    image = curv.render(*small, size="40x30")
    for ext, magics in MAGIC.items():
        path = tmp_path / ("x" + ext)
        image.save(path)
        head = path.read_bytes()[:8]
        assert any(head.startswith(m) for m in magics), f"{ext}: {head!r}"
    out = tmp_path / "refused"
    out.mkdir()
    for name in ("x.bmpx", "x", "x.svg"):
        with pytest.raises(curv.UsageError, match=r"\.png, \.jpg"):
            image.save(out / name)
    assert list(out.iterdir()) == []


def test_image_save_refuses_other_dtypes_and_shapes(small, tmp_path):
    """A float image in [0, 1] would be cast to an all-black PNG: refused instead, and nothing is
    written."""
    image = curv.render(*small, method="rusinkiewicz", lines="contours", size="32x24")
    out = tmp_path / "x.png"
    for bad in (image.astype(np.float64) / 255.0, image[:, :, :3], image[:, :, 0]):
        with pytest.raises(curv.UsageError):
            bad.view(curv.Image).save(out)
    assert not out.exists()
    image.save(out)
    assert out.stat().st_size > 0
