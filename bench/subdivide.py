#!/usr/bin/python3
"""Large test meshes for the benchmarks: each level splits every triangle
into four at its edges' midpoints (the surface and its topology unchanged,
four times the faces).

    bench/subdivide.py LEVELS IN.ply OUT.ply

IN.ply is a binary little-endian PLY with float x, y, z vertices (and no
other vertex property) and triangles as `list uchar int` (what `meshcoarsen
convert` writes); OUT.ply is written alike. The dragon (871,414 faces) gives
3,485,656 faces at one level and 13,942,624 at two. Needs python3-numpy.
"""
import os
import sys

import numpy as np

FACE = np.dtype([("count", "u1"), ("index", "<i4", (3,))])


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    lines = [line.split() for line in data[:end].decode("ascii", "replace").splitlines()]
    counts, properties, element = {}, {}, None
    for words in lines:
        if words[:1] == ["format"] and words[1:2] != ["binary_little_endian"]:
            raise ValueError(f"{path}: format {words[1]}, binary_little_endian needed")
        if words[:1] == ["element"]:
            element = words[1]
            counts[element] = int(words[2])
            properties[element] = []
        elif words[:1] == ["property"]:
            properties[element].append(" ".join(words[1:]))
    if properties.get("vertex") != ["float x", "float y", "float z"] or properties.get("face") != [
        "list uchar int vertex_indices"
    ]:
        raise ValueError(f"{path}: float x, y, z vertices and list uchar int faces needed")
    at = end + len(b"end_header\n")
    vertices = np.frombuffer(data, "<f4", counts["vertex"] * 3, at).reshape(-1, 3)
    faces = np.frombuffer(data, FACE, counts["face"], at + vertices.nbytes)
    if np.any(faces["count"] != 3):
        raise ValueError(f"{path}: faces other than triangles")
    return vertices.astype(np.float64), faces["index"].astype(np.int64)


def subdivide(vertices, faces):
    corners = [faces[:, 0], faces[:, 1], faces[:, 2]]
    # the edges opposite corner 2, 0 and 1: (0 1), (1 2), (2 0)
    a = np.concatenate(corners)
    b = np.concatenate(corners[1:] + corners[:1])
    low, high = np.minimum(a, b), np.maximum(a, b)
    keys = low * len(vertices) + high
    unique, inverse = np.unique(keys, return_inverse=True)
    midpoints = 0.5 * (vertices[unique // len(vertices)] + vertices[unique % len(vertices)])
    mid = (inverse + len(vertices)).reshape(3, -1)  # mid[0]: of edge 01, mid[1]: 12, mid[2]: 20
    v0, v1, v2 = corners
    m01, m12, m20 = mid
    new_faces = np.concatenate(
        [
            np.stack([v0, m01, m20], 1),
            np.stack([m01, v1, m12], 1),
            np.stack([m20, m12, v2], 1),
            np.stack([m01, m12, m20], 1),
        ]
    )
    return np.concatenate([vertices, midpoints]), new_faces


def write_ply(path, vertices, faces):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    records = np.empty(len(faces), FACE)
    records["count"] = 3
    records["index"] = faces
    temp = path + ".part"
    with open(temp, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(vertices.astype("<f4").tobytes())
        f.write(records.tobytes())
    os.replace(temp, path)


def main():
    if len(sys.argv) != 4 or not sys.argv[1].isdigit():
        print(__doc__.strip().split("\n\n")[1].strip(), file=sys.stderr)
        return 2
    try:
        vertices, faces = read_ply(sys.argv[2])
    except (OSError, ValueError) as e:
        print(f"subdivide.py: {e}", file=sys.stderr)
        return 1
    for _ in range(int(sys.argv[1])):
        vertices, faces = subdivide(vertices, faces)
    write_ply(sys.argv[3], vertices, faces)
    print(f"subdivide.py: wrote {sys.argv[3]}: {len(vertices)} vertices, {len(faces)} faces")
    return 0


if __name__ == "__main__":
    sys.exit(main())
