#!/usr/bin/env python3
"""Writes the binary files of the reader's test corpus (deterministic; re-run to regenerate).

Malformed files go next to this script (tests/data/malformed/, each listed with its expected
message in expected.tsv); small valid binary files go to ../valid/. The ascii files of both folders
are hand-written and committed as they are.
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
VALID = os.path.join(HERE, "..", "valid")

TETRA_V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3)]
# Unit cube scaled by (0.5, 1.25, 2), outward quads.
CUBE_V = [(0.5 * (i in (1, 2, 5, 6)), 1.25 * (i in (2, 3, 6, 7)), 2.0 * (i >= 4)) for i in range(8)]
CUBE_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def write(folder, name, data):
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def ply_header(fmt, vertex_count, face_count=None, vertex_props=("float x", "float y", "float z"),
               face_list="list uchar int vertex_indices", extra=""):
    h = "ply\nformat %s 1.0\nelement vertex %d\n" % (fmt, vertex_count)
    h += "".join("property %s\n" % p for p in vertex_props)
    h += extra
    if face_count is not None:
        h += "element face %d\nproperty %s\n" % (face_count, face_list)
    h += "end_header\n"
    return h.encode("ascii")


def ply_tetra(fmt="binary_little_endian", verts=TETRA_V, faces=TETRA_F, index="i"):
    e = "<" if fmt == "binary_little_endian" else ">"
    data = ply_header(fmt, len(verts), len(faces))
    for v in verts:
        data += struct.pack(e + "3f", *v)
    for f in faces:
        data += struct.pack(e + "B", len(f)) + struct.pack(e + "%d%s" % (len(f), index), *f)
    return data


def stl_binary(tris, header=b"solid written by make_binary.py", count=None):
    data = header.ljust(80, b" ")[:80]
    data += struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        data += struct.pack("<3f", 0.0, 0.0, 0.0)
        for v in t:
            data += struct.pack("<3f", *v)
        data += struct.pack("<H", 0)
    return data


def tetra_soup():
    return [[TETRA_V[i] for i in f] for f in TETRA_F]


def malformed():
    m = HERE
    nan = float("nan")
    inf = float("inf")
    # NaN coordinate in vertex 2.
    write(m, "ply_binary_nan.ply", ply_tetra(verts=[TETRA_V[0], TETRA_V[1], (0.0, nan, 0.0), TETRA_V[3]]))
    # Cut in the middle of the face data (after 2.5 faces).
    full = ply_tetra()
    write(m, "ply_binary_truncated.ply", full[: len(full) - 2 * 13 + 6])
    # Cut inside the vertex data: the declared counts cannot fit.
    header_len = len(ply_header("binary_little_endian", 4, 4))
    write(m, "ply_binary_truncated_vertices.ply", full[: header_len + 30])
    # element vertex 4000000000 (OpenMesh: bad_alloc).
    write(m, "ply_binary_huge_count.ply",
          ply_header("binary_little_endian", 4000000000, 1) + struct.pack("<3f", 0, 0, 0) * 3)
    # element vertex 2000000000 (fits an int, not the file).
    write(m, "ply_binary_large_count.ply",
          ply_header("binary_little_endian", 2000000000) + struct.pack("<3f", 0, 0, 0) * 3)
    # Negative and out-of-range indices.
    write(m, "ply_binary_negative_index.ply", ply_tetra(faces=[(0, 2, 1), (0, 1, 3), (1, -1, 3), (2, 0, 3)]))
    write(m, "ply_binary_index_out_of_range.ply", ply_tetra(faces=[(0, 2, 1), (0, 1, 7), (1, 2, 3), (2, 0, 3)]))
    # A face list whose uint count claims 4000000000 items.
    data = ply_header("binary_little_endian", 4, 1, face_list="list uint int vertex_indices")
    for v in TETRA_V:
        data += struct.pack("<3f", *v)
    data += struct.pack("<I", 4000000000) + struct.pack("<3i", 0, 1, 2)
    write(m, "ply_binary_huge_list.ply", data)
    # Two-vertex face.
    write(m, "ply_binary_face_two_vertices.ply", ply_tetra(faces=[(0, 2, 1), (0, 1)]))
    # Big-endian with an infinite normal in vertex 3.
    props = ("float x", "float y", "float z", "float nx", "float ny", "float nz")
    data = ply_header("binary_big_endian", 4, 4, vertex_props=props)
    for i, v in enumerate(TETRA_V):
        data += struct.pack(">3f", *v) + struct.pack(">3f", 0.0, inf if i == 3 else 0.0, 1.0)
    for f in TETRA_F:
        data += struct.pack(">B3i", 3, *f)
    write(m, "ply_binary_be_normal_inf.ply", data)
    # Bytes after the last element (declared counts too small).
    write(m, "ply_binary_trailing_bytes.ply", ply_tetra() + struct.pack("<B3i", 3, 0, 1, 2))
    # A range_grid list that runs past the end of the file.
    extra = "element range_grid 2\nproperty list uchar int vertex_indices\n"
    data = ply_header("binary_little_endian", 4, None, extra=extra)
    for v in TETRA_V:
        data += struct.pack("<3f", *v)
    data += struct.pack("<Bi", 1, 0) + struct.pack("<B2i", 9, 1, 2)
    write(m, "ply_binary_range_grid_truncated.ply", data)
    # Binary STL: truncated (a header starting with "solid", count 4, three and a half triangles).
    full = stl_binary(tetra_soup())
    write(m, "stl_binary_truncated.stl", full[: len(full) - 25])
    # Count says 5, four triangles present.
    write(m, "stl_binary_count_mismatch.stl", stl_binary(tetra_soup(), count=5))
    # Count 0xFFFFFFFF in an 84-byte file.
    write(m, "stl_binary_huge_count.stl", stl_binary([], header=b"binary", count=0xFFFFFFFF))
    # Zero triangles.
    write(m, "stl_binary_zero_triangles.stl", stl_binary([], header=b"binary"))
    # NaN in triangle 2.
    soup = tetra_soup()
    soup[2][1] = (nan, 0.0, 1.0)
    write(m, "stl_binary_nan.stl", stl_binary(soup, header=b"binary"))
    # Random bytes under every mesh extension.
    rng = random.Random(20070704)
    for ext in ("obj", "ply", "stl", "off", "xyz"):
        write(m, "random_bytes." + ext, bytes(rng.randrange(256) for _ in range(4096)))


def valid():
    v = VALID
    os.makedirs(v, exist_ok=True)
    write(v, "tetra_binary_le.ply", ply_tetra())
    # Big-endian cube of quads with an extra vertex property and a range_grid element.
    extra = "element range_grid 3\nproperty list uchar int vertex_indices\n"
    props = ("float x", "float y", "float z", "float confidence", "uchar intensity")
    data = ply_header("binary_big_endian", 8, None, vertex_props=props, extra=extra)
    data = data.replace(b"end_header\n",
                        b"element face 6\nproperty list uchar int vertex_indices\nend_header\n")
    for i, p in enumerate(CUBE_V):
        data += struct.pack(">3ffB", *p, 0.5, i)
    data += struct.pack(">B", 0) + struct.pack(">Bi", 1, 3) + struct.pack(">B2i", 2, 4, 5)
    for q in CUBE_Q:
        data += struct.pack(">B4i", 4, *q)
    write(v, "cube_quads_binary_be.ply", data)
    # The same without range_grid (OpenMesh 9.0 cannot skip a binary range_grid: the oracle
    # test reads this one).
    data = ply_header("binary_big_endian", 8, 6, vertex_props=props)
    for i, p in enumerate(CUBE_V):
        data += struct.pack(">3ffB", *p, 0.5, i)
    for q in CUBE_Q:
        data += struct.pack(">B4i", 4, *q)
    write(v, "cube_quads_binary_be_extra_props.ply", data)
    # Binary STL of the cube (12 triangles, 8 vertices after welding), header starting "solid".
    tris = []
    for q in CUBE_Q:
        tris.append([CUBE_V[q[0]], CUBE_V[q[1]], CUBE_V[q[2]]])
        tris.append([CUBE_V[q[0]], CUBE_V[q[2]], CUBE_V[q[3]]])
    write(v, "cube_binary.stl", stl_binary(tris))


if __name__ == "__main__":
    malformed()
    valid()
