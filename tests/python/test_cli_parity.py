"""The bindings against the curv command: same input and options must give bit-identical numbers
(the CLI prints every number round-trip, so np.array_equal is the right test), the same labels,
the same pixels, and the same option names (the CLI's help is the one source of truth)."""

import json
import os
import re

import numpy as np
import pytest

import curv

STATUSES_WITH_ESTIMATE = ("ok", "not_converged", "truncated")


def assert_same_as_csv(result, table, columns_of):
    """Every CSV column equal to the result's: first the rows with an estimate, then all rows
    (the spec says rows without one are 0 in Python, as the CSV writes them)."""
    ours = columns_of(result)
    assert set(ours) == set(table), f"columns differ: python {sorted(ours)}, CSV {sorted(table)}"
    assert len(result) == len(table["status"])
    assert np.array_equal(ours["status"], table["status"]), "statuses differ"
    has = np.isin(table["status"], STATUSES_WITH_ESTIMATE)
    assert np.array_equal(result.ok, has)
    for name in sorted(set(table) - {"status"}):
        mine, theirs = ours[name], table[name]
        if name.startswith("se_"):
            # float32 in Python; the CSV prints the float32's shortest round-trip digits.
            assert mine.dtype == np.float32
            theirs = theirs.astype(np.float32)
        else:
            assert mine.dtype == np.float64, f"{name}: dtype {mine.dtype}"
        differ = np.flatnonzero(has & (mine != theirs))
        assert differ.size == 0, (
            f"column {name}: {differ.size} rows with an estimate differ, first row {differ[0]}: "
            f"python {mine[differ[0]]!r}, CLI {theirs[differ[0]]!r}")
        assert np.array_equal(mine, theirs), f"column {name}: rows without an estimate differ"


# (CLI flags, the same as Python keywords).
ESTIMATE_CASES = [
    ((), {}),
    (("-m", "rusinkiewicz"), {"method": "rusinkiewicz"}),
    (("-m", "cubic"), {"method": "cubic"}),
    (("--derivatives",), {"derivatives": True}),
    (("-m", "robust-edge"), {"method": "robust-edge"}),
    (("-m", "normal-cycle"), {"method": "normal-cycle"}),
    (("-m", "normal-cycle-ball", "--radius", "3"), {"method": "normal-cycle-ball", "radius": 3}),
    (("-m", "rusinkiewicz", "--derivatives"), {"method": "rusinkiewicz", "derivatives": True}),
    (("-m", "cubic", "--rings", "3", "--derivatives"),
     {"method": "cubic", "rings": 3, "derivatives": True}),
    (("--paper",), {"paper": True}),
    (("--region-scale", "2.5", "--max-iterations", "5", "--normals", "max"),
     {"region_scale": 2.5, "max_iterations": 5, "normals": "max"}),
    (("-m", "rusinkiewicz", "--normals", "robust:1"),
     {"method": "rusinkiewicz", "normals": "robust:1"}),
]


@pytest.mark.parametrize("flags, options", ESTIMATE_CASES,
                         ids=[" ".join(f) or "default" for f, _ in ESTIMATE_CASES])
def test_estimate_equals_cli(examples, cli_estimate, columns_of, flags, options):
    path = str(examples / "fandisk.off")
    table = cli_estimate(path, *flags)
    result = curv.estimate(curv.read(path), **options)
    assert result.method == options.get("method", "robust")
    assert_same_as_csv(result, table, columns_of)
    if result.se_k1 is not None:
        np.testing.assert_array_equal(result.confidence,
                                      np.column_stack([result.se_k1, result.se_k2]))


def test_estimate_from_arrays_equals_from_file(fandisk):
    """curv.estimate(V, F) and estimate(Surface) are one computation."""
    V, F = fandisk.arrays()
    a, b = curv.estimate(fandisk, method="cubic"), curv.estimate(V, F, method="cubic")
    for name in ("k1", "k2", "d1", "d2", "normals", "status"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_estimate_point_clouds_equal_cli(shared_data, cli_estimate, columns_of):
    """A real point cloud with normals (xyz): robust and cubic (kNN) against the CLI."""
    path = str(shared_data / "clouds" / "cgal_kitten_normals.xyz")
    cloud = curv.read(path)
    assert cloud.kind == "point_cloud" and cloud.N is not None and cloud.num_faces == 0
    for method in ("robust", "cubic"):
        assert_same_as_csv(curv.estimate(cloud, method=method),
                           cli_estimate(path, "-m", method), columns_of)
    # The same cloud from arrays, normals passed as a strided view: the same numbers.
    wide = np.zeros((cloud.num_vertices, 6))
    wide[:, 1::2] = cloud.N
    again = curv.Surface.from_arrays(np.array(cloud.V), N=wide[:, 1::2])
    assert again.kind == "point_cloud" and again.source == ""
    assert np.array_equal(again.N, cloud.N)
    assert np.array_equal(curv.estimate(again).k1, curv.estimate(cloud).k1)


def test_estimate_unreferenced_vertices_equal_cli(shared_data, cli_estimate, columns_of):
    """The bunny has 1,113 unreferenced vertices: rows without an estimate, zeros in both."""
    path = str(shared_data / "meshes" / "stanford_bunny_bun_zipper.ply")
    result = curv.estimate(curv.read(path), method="rusinkiewicz")
    unreferenced = np.asarray(result.status_names) == "unreferenced"
    assert unreferenced.sum() > 1000
    assert not result.ok[unreferenced].any()
    assert np.all(result.k1[unreferenced] == 0) and np.all(result.d1[unreferenced] == 0)
    assert_same_as_csv(result, cli_estimate(path, "-m", "rusinkiewicz"), columns_of)


def test_read_equals_file_text(examples):
    """curv.read's arrays hold the file's numbers (parsed here by Python's float)."""
    path = examples / "fandisk.off"
    tokens = path.read_text().split()
    assert tokens[0] == "OFF"
    n, m = int(tokens[1]), int(tokens[2])
    body = tokens[4:]
    V = np.array([float(x) for x in body[:3 * n]]).reshape(n, 3)
    faces = np.array([int(x) for x in body[3 * n:3 * n + 4 * m]]).reshape(m, 4)
    assert np.all(faces[:, 0] == 3)
    s = curv.read(str(path))
    assert s.kind == "mesh" and s.source == str(path) and s.N is None
    assert (s.num_vertices, s.num_faces, s.input_face_count) == (n, m, m)
    assert s.V.dtype == np.float64 and s.F.dtype == np.int32 and s.face_source.dtype == np.int32
    assert np.array_equal(s.V, V)
    assert np.array_equal(s.F, faces[:, 1:])
    assert np.array_equal(s.face_source, np.arange(m))


def write_quad_sphere(path, n=8):
    """A cube of n x n quads per side pushed onto the unit sphere, as an OFF of quads (the
    readers fan-triangulate; outputs stay one per input polygon)."""
    index, points, quads = {}, [], []

    def vertex(p):
        key = tuple(np.round(p, 9))
        if key not in index:
            index[key] = len(points)
            points.append(p / np.linalg.norm(p))
        return index[key]

    grid = np.linspace(-1, 1, n + 1)
    for axis in range(3):
        for sign in (-1, 1):
            u, v = [a for a in range(3) if a != axis]
            for i in range(n):
                for j in range(n):
                    corners = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.zeros(3)
                        p[axis], p[u], p[v] = sign, grid[i + di], grid[j + dj]
                        corners.append(vertex(p))
                    # Counter-clockwise from outside: (u, v, axis) right-handed for sign > 0.
                    if (sign > 0) != ((v - u) % 3 == 1):
                        corners.reverse()
                    quads.append(corners)
    with open(path, "w") as out:
        out.write(f"OFF\n{len(points)} {len(quads)} 0\n")
        for p in points:
            out.write(" ".join(repr(float(x)) for x in p) + "\n")
        for q in quads:
            out.write("4 " + " ".join(map(str, q)) + "\n")
    return len(points), len(quads)


def test_polygon_mesh_face_source_and_segment(tmp_path, run_cli):
    path = tmp_path / "quads.off"
    n, quads = write_quad_sphere(path)
    s = curv.read(str(path))
    assert (s.num_vertices, s.num_faces, s.input_face_count) == (n, 2 * quads, quads)
    # Each quad gives two triangles that both point back to it.
    assert np.array_equal(np.bincount(s.face_source, minlength=quads), np.full(quads, 2))
    k = curv.estimate(s)
    assert k.ok.all() and np.abs(k.mean - 1).max() < 0.1  # a coarse unit sphere, outward
    labels = curv.segment(s, clusters=3)
    assert labels.dtype == np.int32 and labels.shape == (quads,)
    run_cli("segment", path, "-o", tmp_path / "q.seg", "-q", "-k", "3")
    assert np.array_equal(labels, np.loadtxt(tmp_path / "q.seg", dtype=np.int64))


SEGMENT_CASES = [
    ((), {}),
    (("-m", "rusinkiewicz", "-k", "4", "-r", "5", "--seed", "3", "--no-rectify"),
     {"method": "rusinkiewicz", "clusters": 4, "regions": 5, "seed": 3, "no_rectify": True}),
    (("-t", "0.05", "--sharp-angle", "45", "--curvature-scale", "2"),
     {"merge_threshold": 0.05, "sharp_angle": 45, "curvature_scale": 2}),
]


@pytest.mark.parametrize("flags, options", SEGMENT_CASES,
                         ids=[" ".join(f) or "default" for f, _ in SEGMENT_CASES])
def test_segment_equals_cli(examples, fandisk, run_cli, tmp_path, flags, options):
    run_cli("segment", examples / "fandisk.off", "-o", tmp_path / "x.seg", "-q", *flags)
    expected = np.loadtxt(tmp_path / "x.seg", dtype=np.int64)
    labels = curv.segment(fandisk, **options)
    assert labels.dtype == np.int32 and labels.shape == (fandisk.input_face_count,)
    assert np.array_equal(labels, expected)
    assert labels.min() == 0 and np.array_equal(np.unique(labels), np.arange(labels.max() + 1))


def test_segment_reuses_curvature(fandisk):
    """curvature= skips the estimate and changes nothing (as the CLI's --curvature, whose labels
    equal those of a segment that estimates)."""
    for method in ("robust", "rusinkiewicz"):
        direct = curv.segment(fandisk, method=method)
        reused = curv.segment(fandisk, curvature=curv.estimate(fandisk, method=method))
        assert np.array_equal(direct, reused), method


RENDER_CASES = [
    ("nefertiti_lowres.obj", ("-m", "rusinkiewicz", "--size", "200x160"),
     {"method": "rusinkiewicz", "size": "200x160"}),
    ("fandisk.off",
     ("-m", "cubic", "--size", "160x120", "--view", "150,-40", "--lines",
      "contours,ridges,valleys,apparent,boundaries", "--colors", "--shade", "lambert",
      "--line-width", "1.5", "--supersample", "2"),
     {"method": "cubic", "size": "160x120", "view": "150,-40",
      "lines": "contours,ridges,valleys,apparent,boundaries", "colors": True, "shade": "lambert",
      "line_width": 1.5, "supersample": 2}),
    ("fandisk.off",
     ("-m", "rusinkiewicz", "--size", "150x110", "--lookat", "3,20,3,0,15,0", "--fov", "30",
      "--no-fade", "--feature-size", "0.05", "--sc-threshold", "0.02", "--ar-threshold", "0.2",
      "--lines", "contours,suggestive,apparent", "--normals", "area"),
     {"method": "rusinkiewicz", "size": "150x110", "lookat": "3,20,3,0,15,0", "fov": 30,
      "no_fade": True, "feature_size": 0.05, "sc_threshold": 0.02, "ar_threshold": 0.2,
      "lines": "contours,suggestive,apparent", "normals": "area"}),
]


@pytest.mark.parametrize("mesh, flags, options", RENDER_CASES,
                         ids=[f"{case[0]}-{i}" for i, case in enumerate(RENDER_CASES)])
def test_render_equals_cli(examples, run_cli, read_png, tmp_path, mesh, flags, options):
    path = examples / mesh
    run_cli("render", path, "-o", tmp_path / "x.png", "-q", *flags)
    expected = read_png(tmp_path / "x.png")
    image = curv.render(curv.read(str(path)), **options)
    assert isinstance(image, np.ndarray) and image.dtype == np.uint8
    width, height = map(int, options["size"].split("x"))
    assert image.shape == (height, width, 4) == expected.shape
    assert np.array_equal(np.asarray(image), expected)
    assert len(np.unique(expected.reshape(-1, 4), axis=0)) > 2, "a blank picture proves nothing"
    # Image.save writes the same pixels, atomically: no temporary file left beside it.
    image.save(str(tmp_path / "y.png"))
    assert np.array_equal(read_png(tmp_path / "y.png"), expected)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.png", "y.png"]


def test_render_views_equal_cli(examples, run_cli, read_png, tmp_path):
    """views= draws the sweep of `curv render --views`: the same pixels per view, and each
    image's camera holds the numbers of the command's camera JSON."""
    path = examples / "fandisk.off"
    run_cli("render", path, "-o", tmp_path / "v.png", "-q", "-m", "rusinkiewicz", "--size",
            "90x70", "--views", "ring:3:15", "--up", "y")
    images = curv.render(curv.read(str(path)), method="rusinkiewicz", size="90x70",
                         views="ring:3:15", up="y")
    assert isinstance(images, list) and len(images) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        f"v_00{i}.{e}" for i in range(3) for e in ("json", "png")]
    for i, image in enumerate(images):
        assert np.array_equal(np.asarray(image), read_png(tmp_path / f"v_00{i}.png"))
        with open(tmp_path / f"v_00{i}.json") as f:
            sidecar = json.load(f)["camera"]
        for key in ("eye", "target", "up", "model_view", "projection"):
            assert np.array_equal(image.camera[key], np.array(sidecar[key])), key
        for key in ("fov_y_degrees", "width", "height", "near", "far"):
            assert image.camera[key] == sidecar[key], key
    assert not np.array_equal(np.asarray(images[0]), np.asarray(images[1]))


def test_png_decoder_agrees_with_matplotlib(examples, run_cli, read_png, tmp_path):
    """The suite's own PNG decoder, checked once against an independent one."""
    image = pytest.importorskip("matplotlib.image",
                                reason="matplotlib is not installed: decoder cross-check skipped")
    run_cli("render", examples / "fandisk.off", "-o", tmp_path / "x.png", "-q", "--size",
            "120x90", "--shade", "toon", "-m", "rusinkiewicz")
    reference = np.round(image.imread(str(tmp_path / "x.png")) * 255).astype(np.uint8)
    assert np.array_equal(read_png(tmp_path / "x.png"), reference)


GENERATE_CASES = [
    (("-s", "torus", "-t", "irregular", "-n", "5000", "--seed", "3", "--noise", "0.1"),
     {"surface": "torus", "tessellation": "irregular", "vertices": 5000, "seed": 3, "noise": 0.1}),
    (("-s", "rounded-box", "-t", "slivers", "-n", "3000", "--slivers", "0.1"),
     {"surface": "rounded-box", "tessellation": "slivers", "vertices": 3000, "slivers": 0.1}),
]


@pytest.mark.parametrize("flags, options", GENERATE_CASES, ids=["torus", "rounded-box-slivers"])
def test_generate_equals_cli(run_cli, read_csv, tmp_path, flags, options):
    run_cli("generate", *flags, "-o", tmp_path / "g.off", "--truth", tmp_path / "g.csv",
            "--regions", tmp_path / "g.seg", "-q")
    g = curv.generate(**options)
    s = curv.read(str(tmp_path / "g.off"))
    assert np.array_equal(g.surface.V, s.V) and np.array_equal(g.surface.F, s.F)
    truth = read_csv(tmp_path / "g.csv")
    t = g.truth
    assert np.array_equal(t.k1, truth["k1"]) and np.array_equal(t.k2, truth["k2"])
    for name, block in (("n", t.normals), ("d1", t.d1), ("d2", t.d2)):
        for axis, letter in enumerate("xyz"):
            assert np.array_equal(block[:, axis], truth[name + letter]), name + letter
    for axis, letter in enumerate("abcd"):
        assert np.array_equal(t.derivatives[:, axis], truth[letter]), letter
    assert np.array_equal(np.asarray(t.interior, dtype=bool), truth["interior"] != 0)
    assert np.array_equal(np.asarray(t.derivatives_valid, dtype=bool), truth["dcurv_valid"] != 0)
    assert np.array_equal(g.regions, np.loadtxt(tmp_path / "g.seg", dtype=np.int64))


def test_evaluate_equals_cli_eval(run_cli, read_csv, generated, tmp_path):
    run_cli("eval", "-s", "torus", "-t", "irregular", "-n", "10000", "-m", "robust,rusinkiewicz",
            "--csv", tmp_path / "e.csv", "-q")
    table = read_csv(tmp_path / "e.csv")
    g = generated("torus", "irregular")
    for row, method in enumerate(table["method"]):
        stats = curv.evaluate(curv.estimate(g.surface, method=method), g.truth)
        assert table["vertices"][row] == g.surface.num_vertices
        assert stats["failed"] == table["failed"][row]
        for key, column in (("rms_k1", "rms_k1"), ("rms_k2", "rms_k2"), ("rms_mean", "rms_mean"),
                            ("normal_error_mean_deg", "normal_err_deg"),
                            ("normal_error_p99_deg", "normal_err_p99_deg"),
                            ("direction_error_mean_deg", "dir_err_deg")):
            assert stats[key] == table[column][row], f"{method} {key}"
        assert 100 * stats["gross_fraction"] == pytest.approx(table["gross_pct"][row], abs=1e-9)


def test_methods_equal_cli(run_cli):
    rows = {}
    for line in run_cli("methods").splitlines():
        words = line.split()
        if not words:
            continue
        flags = set()
        rest = words[1:]
        while rest and rest[0] in ("mesh", "cloud", "derivatives"):
            flags.add(rest.pop(0))
        rows[words[0]] = (flags, " ".join(rest))
    listed = curv.methods()
    assert [m["name"] for m in listed] == list(rows)
    for m in listed:
        flags, summary = rows[m["name"]]
        assert bool(m["meshes"]) == ("mesh" in flags), m["name"]
        assert bool(m["point_clouds"]) == ("cloud" in flags), m["name"]
        assert bool(m["derivatives"]) == ("derivatives" in flags), m["name"]
        assert " ".join(m["summary"].split()) == summary


# Flags of each subcommand that are about files or the terminal, not options of the computation
# (the spec gives them no keyword), or about reading the input: --keep-orientation is
# curv.read(path, keep_orientation=True) (test_read_keeps_orientation_when_asked). Every other
# flag must be a documented keyword.
CLI_ONLY = {
    "estimate": {"help", "help-all", "quiet", "output", "csv", "ascii", "float", "precision",
                 "diagnostics", "refine-normals", "keep-orientation"},
    "segment": {"help", "help-all", "quiet", "output", "ply", "png", "view", "size", "ascii",
                "json", "keep-orientation"},
    "render": {"help", "help-all", "quiet", "output", "compare", "curvature", "svg", "stats",
               "keep-orientation"},
}
PYTHON_FUNCTION = {"estimate": "estimate", "segment": "segment", "render": "render"}


def long_flags(help_text):
    return sorted(typed_flags(help_text))


def typed_flags(help_text):
    """{flag: its value type in the help (TEXT, FLOAT, INT, UINT) or None for a switch}."""
    found = re.findall(r"^\s+(?:-\w,)?--([a-z][a-z0-9-]*)(?:\s+(TEXT|FLOAT|INT|UINT)\b)?",
                       help_text, re.M)
    return {flag: kind or None for flag, kind in found}


@pytest.mark.parametrize("command", sorted(CLI_ONLY))
def test_cli_flags_are_documented_keywords(run_cli, command):
    """One source of truth: `curv COMMAND --help` and the Python docstring name the same options
    (--region-scale <-> region_scale)."""
    flags = long_flags(run_cli(command, "--help"))
    if command == "estimate":
        assert "region-scale" in flags
    assert len(flags) > len(CLI_ONLY[command])
    doc = getattr(curv, PYTHON_FUNCTION[command]).__doc__ or ""
    missing = [f for f in flags if f not in CLI_ONLY[command]
               and not re.search(r"\b%s\b" % f.replace("-", "_"), doc)]
    assert not missing, f"curv.{command}.__doc__ does not document {missing}"


def test_estimate_accepts_every_cli_option(run_cli, icosphere):
    """Each `curv estimate` flag (with '-' -> '_') is a keyword: given a value of the type the
    help shows, it may refuse the value (UsageError) but never the keyword (TypeError)."""
    V, F = icosphere(2)
    flags = typed_flags(run_cli("estimate", "--help"))
    sample = {None: True, "TEXT": "auto", "FLOAT": 2.0, "INT": 2, "UINT": 2}
    known_text = {"method": "robust", "refine_sampling": "edges", "residual_scaling": "length"}
    for flag, kind in sorted(flags.items()):
        if flag in CLI_ONLY["estimate"]:
            continue
        keyword = flag.replace("-", "_")
        value = known_text.get(keyword, sample[kind])
        try:
            curv.estimate(V, F, **{keyword: value})
        except curv.UsageError:
            pass  # known keyword, value refused: the keyword exists, which is what this checks
        except TypeError as error:
            pytest.fail(f"--{flag} has no keyword {keyword}: {error}")


def test_read_keeps_orientation_when_asked(tmp_path):
    """Faces wound inconsistently are oriented by read() as by the command, or kept when asked."""
    s = curv.read(os.path.join(os.environ["CURV_SOURCE_DIR"], "examples", "fandisk.off"))
    F = s.F.copy()
    F[1::2] = F[1::2, ::-1]  # every other face reversed
    path = tmp_path / "mixed.off"
    with open(path, "w") as out:
        out.write(f"OFF\n{s.num_vertices} {s.num_faces} 0\n")
        for p in s.V:
            out.write(f"{p[0]!r} {p[1]!r} {p[2]!r}\n")
        for t in F:
            out.write(f"3 {t[0]} {t[1]} {t[2]}\n")
    fixed = curv.read(path)
    kept = curv.read(path, keep_orientation=True)
    assert np.array_equal(np.sort(fixed.F, axis=1), np.sort(s.F, axis=1))
    # Reoriented: each face runs as the original's does (a rotation of its corners).
    same = [(tuple(a) in {tuple(np.roll(b, k)) for k in range(3)}) for a, b in zip(fixed.F, s.F)]
    assert all(same)
    assert np.array_equal(kept.F, F)
