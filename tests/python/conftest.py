"""Shared fixtures of the curv Python suite.

ctest runs it as `python3 -m pytest tests/python` with
  PYTHONPATH=<build>/python        the built `curv` package,
  CURV_EXE=<build>/apps/curv       the command the bindings must agree with bit for bit,
  CURV_SOURCE_DIR=<repo root>      examples/, tests/data/ and ../shared/data/.
The helpers are fixtures (not a module of their own) so that the suite is this folder's
conftest.py and test_*.py files and nothing else.
"""

import csv
import functools
import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

try:
    import curv
except ImportError as error:  # a wrong PYTHONPATH would otherwise look like a test failure
    raise ImportError(
        f"cannot import the curv module ({error}); run the suite with "
        "PYTHONPATH=<build>/python (the folder holding curv/_curv*.so)") from error

@pytest.fixture(scope="session")
def source_dir():
    """The repository root: CURV_SOURCE_DIR, else two folders above this file."""
    value = os.environ.get("CURV_SOURCE_DIR")
    root = Path(value) if value else Path(__file__).resolve().parents[2]
    if not (root / "examples" / "fandisk.off").is_file():
        pytest.fail(f"CURV_SOURCE_DIR={root} is not the curv repository (no examples/fandisk.off)")
    return root


@pytest.fixture(scope="session")
def examples(source_dir):
    return source_dir / "examples"


@pytest.fixture(scope="session")
def shared_data(source_dir):
    """../shared/data beside the repository; the tests that need it skip when it is absent."""
    data = source_dir.parent / "shared" / "data"
    if not data.is_dir():
        pytest.skip(f"{data} is absent: the tests on the shared real-world data are skipped")
    return data


@pytest.fixture(scope="session")
def curv_exe():
    """The curv command. Missing CURV_EXE is a broken test setup, so it fails, never skips."""
    value = os.environ.get("CURV_EXE")
    if not value:
        pytest.fail("CURV_EXE is not set: point it at the curv command of the same build "
                    "(e.g. CURV_EXE=build-dev/apps/curv)")
    exe = Path(value)
    if not (exe.is_file() and os.access(exe, os.X_OK)):
        pytest.fail(f"CURV_EXE={value} is not an executable file")
    return exe


@pytest.fixture(scope="session")
def run_cli(curv_exe):
    """run_cli(*args) runs the curv command, expects exit code 0 and returns its stdout."""

    def run(*args, expect_rc=0):
        done = subprocess.run([str(curv_exe), *map(str, args)], capture_output=True, text=True,
                              timeout=300, check=False)
        assert done.returncode == expect_rc, (
            f"curv {' '.join(map(str, args))} exited {done.returncode}: {done.stderr.strip()}")
        return done.stdout

    return run


def read_table(path):
    """A CSV as written by the curv command: {column: float64 array}, plus 'status' (str array)
    when the file has it. Python's float() parses the round-trip digits the CLI prints exactly."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    table = {}
    for j, name in enumerate(header):
        column = [row[j] for row in body]
        if name in ("status", "surface", "tessellation", "method", "normals", "kind"):
            table[name] = np.array(column, dtype=object)
        else:
            table[name] = np.array([float(x) for x in column], dtype=np.float64)
    return table


@pytest.fixture(scope="session")
def read_csv():
    return read_table


@pytest.fixture(scope="session")
def cli_estimate(run_cli, tmp_path_factory):
    """cli_estimate(input, *flags) -> the CSV table of `curv estimate INPUT ... --csv`, cached:
    several tests compare against the same run."""

    @functools.lru_cache(maxsize=None)
    def estimate(path, *flags):
        out = tmp_path_factory.mktemp("cli_estimate")
        run_cli("estimate", path, "-o", out / "tmp.ply", "--csv", out / "tmp.csv", "-q", *flags)
        return read_table(out / "tmp.csv")

    return estimate


def curvature_columns(result):
    """The columns `curv estimate --csv` would write for `result`, keyed by their CSV names."""
    columns = {"k1": result.k1, "k2": result.k2}
    for name, block in (("d1", result.d1), ("d2", result.d2), ("n", result.normals)):
        for axis, letter in enumerate("xyz"):
            columns[name + letter] = block[:, axis]
    if result.derivatives is not None:
        for axis, letter in enumerate("abcd"):
            columns[letter] = result.derivatives[:, axis]
    if result.se_k1 is not None:
        columns["se_k1"] = result.se_k1
        columns["se_k2"] = result.se_k2
    # status_names: one CSV name per vertex; curv.status_names: the names of the codes.
    names = np.asarray(result.status_names, dtype=object)
    assert names.shape == result.status.shape
    assert np.array_equal(names, np.asarray(curv.status_names, dtype=object)[result.status])
    columns["status"] = names
    return columns


@pytest.fixture(scope="session")
def columns_of():
    return curvature_columns


def decode_png(path):
    """The pixels of an 8-bit, non-interlaced PNG as a (H, W, C) uint8 array.

    Small and strict on purpose: numpy is the only dependency the suite may assume, and a
    decoder that checks every CRC cannot hide a corrupt file written by Image.save."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG file"
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert zlib.crc32(kind + body) == crc, f"{path}: bad CRC in chunk {kind!r}"
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    assert header is not None, f"{path}: no IHDR chunk"
    width, height, depth, color, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(color)
    assert depth == 8 and interlace == 0 and channels, f"{path}: unsupported PNG {header}"
    stride = width * channels
    raw = zlib.decompress(b"".join(idat))
    assert len(raw) == height * (stride + 1), f"{path}: pixel data has the wrong size"
    image = np.zeros((height, stride), dtype=np.uint8)
    prev = [0] * stride
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], list(raw[start + 1:start + 1 + stride])
        if kind == 0:
            cur = line
        elif kind == 2:  # Up
            cur = [(a + b) & 255 for a, b in zip(line, prev)]
        elif kind in (1, 3, 4):  # Sub, Average, Paeth: each byte depends on the one before
            cur = [0] * stride
            for i in range(stride):
                left = cur[i - channels] if i >= channels else 0
                up = prev[i]
                if kind == 1:
                    pred = left
                elif kind == 3:
                    pred = (left + up) >> 1
                else:
                    up_left = prev[i - channels] if i >= channels else 0
                    p = left + up - up_left
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else up_left)
                cur[i] = (line[i] + pred) & 255
        else:
            raise AssertionError(f"{path}: row {y} has filter type {kind}")
        image[y] = cur
        prev = cur
    return image.reshape(height, width, channels)


@pytest.fixture(scope="session")
def read_png():
    return decode_png


@pytest.fixture(scope="session")
def generated():
    """generated(surface, tessellation, vertices=10000, noise=0.0, seed=1): curv.generate, cached
    for the session (generation is deterministic, and several tests share a mesh)."""
    return functools.lru_cache(maxsize=None)(
        lambda surface, tessellation, vertices=10000, noise=0.0, seed=1: curv.generate(
            surface=surface, tessellation=tessellation, vertices=vertices, noise=noise,
            seed=seed))


@pytest.fixture(scope="session")
def fandisk(examples):
    return curv.read(str(examples / "fandisk.off"))


def make_icosphere(subdivisions, radius=1.0):
    """A geodesic sphere (icosahedron, each triangle split in four `subdivisions` times, new
    points pushed onto the sphere), faces counter-clockwise seen from outside. Built here with
    numpy so principal_curvature is tested on arrays that never went through curv.generate."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    points = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
              (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    points = [np.array(p, dtype=float) / np.linalg.norm(p) for p in points]
    for _ in range(subdivisions):
        midpoint = {}

        def middle(i, j):
            key = (min(i, j), max(i, j))
            if key not in midpoint:
                m = points[i] + points[j]
                points.append(m / np.linalg.norm(m))
                midpoint[key] = len(points) - 1
            return midpoint[key]

        split = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            split += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = split
    V = np.array(points) * radius
    F = np.array(faces, dtype=np.int32)
    # The orientation is the test's premise (outward normals give k = +1/R): check it here.
    signed_volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert signed_volume > 0
    return V, F


@pytest.fixture(scope="session")
def icosphere():
    return make_icosphere
