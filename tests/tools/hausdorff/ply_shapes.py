#!/usr/bin/python3
"""Analytic surfaces as ASCII PLY (doubles, printed exactly) for the hausdorff tests and benchmark.

usage: ply_shapes.py sphere OUT.ply RADIUS LEVEL [BUMP]
         icosphere of scripts/shapes.py, radius RADIUS mm, subdivided LEVEL times; with BUMP, every
         vertex moves radially by BUMP * sin(5 x) sin(5 y) sin(5 z) (x, y, z on the unit sphere)
       ply_shapes.py square OUT.ply X0 Y0 SIZE N Z
         the square [X0, X0 + SIZE] x [Y0, Y0 + SIZE] at height Z, N x N cells, two triangles each
       ply_shapes.py binary IN.ply OUT.ply
         the same surface as binary little-endian PLY with float coordinates (for large inputs)
"""
import math
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "scripts"))
import shapes  # noqa: E402  (the project's icosphere)


def write_ascii(path, points, faces):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(points))
        f.write("property double x\nproperty double y\nproperty double z\n")
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces))
        for p in points:
            f.write("%r %r %r\n" % tuple(float(c) for c in p))
        for t in faces:
            f.write("3 %d %d %d\n" % tuple(t))


def read_ascii(path):
    with open(path) as f:
        lines = f.read().split("\n")
    n_v = n_f = 0
    i = 0
    while lines[i] != "end_header":
        words = lines[i].split()
        if words[:2] == ["element", "vertex"]:
            n_v = int(words[2])
        if words[:2] == ["element", "face"]:
            n_f = int(words[2])
        i += 1
    body = lines[i + 1:]
    points = [tuple(map(float, body[k].split())) for k in range(n_v)]
    faces = [tuple(map(int, body[n_v + k].split()[1:4])) for k in range(n_f)]
    return points, faces


def write_binary(path, points, faces):
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(points))
        f.write(b"property float x\nproperty float y\nproperty float z\n")
        f.write(b"element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces))
        f.write(b"".join(struct.pack("<3f", *p) for p in points))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in faces))


def sphere(radius, level, bump):
    points, faces = shapes.icosphere(level, 1.0)
    out = []
    for x, y, z in points:
        r = radius + bump * math.sin(5 * x) * math.sin(5 * y) * math.sin(5 * z)
        out.append((r * x, r * y, r * z))
    return out, faces


def square(x0, y0, size, n, z):
    points = [(x0 + size * i / n, y0 + size * j / n, z) for j in range(n + 1) for i in range(n + 1)]
    faces = []
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i
            faces += [(a, b, c), (a, c, d)]
    return points, faces


def main(argv):
    if len(argv) >= 5 and argv[1] == "sphere":
        bump = float(argv[5]) if len(argv) > 5 else 0.0
        write_ascii(argv[2], *sphere(float(argv[3]), int(argv[4]), bump))
    elif len(argv) == 8 and argv[1] == "square":
        write_ascii(argv[2], *square(float(argv[3]), float(argv[4]), float(argv[5]), int(argv[6]), float(argv[7])))
    elif len(argv) == 4 and argv[1] == "binary":
        write_binary(argv[3], *read_ascii(argv[2]))
    else:
        sys.stderr.write(__doc__)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
