#!/usr/bin/python3
"""Analytic test surfaces as binary PLY (closed ones outward-oriented), for the surface tools.

usage: ply_shapes.py sphere|bumpy-sphere|tunnel|patch OUT.ply [--n N] [--size MM]
  sphere        geodesic sphere of radius SIZE/2 (default 100): the icosahedron with each face cut
                into N x N triangles (default 71: 100,820 triangles; 224: 1,003,520), on the sphere
  bumpy-sphere  the same with radius r + SIZE/25 sin(5x) sin(5y) sin(5z) (x, y, z on the unit sphere)
  tunnel        a 6 x 6 x 2 block (unit SIZE/6) with a 2 x 2 tunnel along z, every voxel face cut into
                N x N squares (default 4): genus 1
  patch         the open height field z = sin(x) cos(0.7 y) over [0, SIZE]^2 (default 10), N x N cells
Prints the number of triangles. Only the standard library is used.
"""
import math
import struct
import sys


def write_ply(path, points, faces):
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\ncomment ply_shapes.py\nelement vertex %d\n"
                 "property double x\nproperty double y\nproperty double z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (len(points), len(faces))).encode())
        f.write(b"".join(struct.pack("<3d", *p) for p in points))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in faces))


def geodesic(n, radius, bump=0.0):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    ico = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
           (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
           (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    index, points, faces = {}, [], []
    for face in ico:
        ids = []
        for i in range(n + 1):
            row = []
            for j in range(n + 1 - i):
                w = (n - i - j, i, j)
                key = tuple(sorted((face[k], w[k]) for k in range(3) if w[k] > 0))
                if key not in index:
                    p = [sum(wt / n * v[c][a] for c, wt in key) for a in range(3)]
                    length = math.sqrt(sum(x * x for x in p))
                    u = [x / length for x in p]
                    r = radius + bump * math.sin(5 * u[0]) * math.sin(5 * u[1]) * math.sin(5 * u[2])
                    index[key] = len(points)
                    points.append(tuple(r * x for x in u))
                row.append(index[key])
            ids.append(row)
        for i in range(n):
            for j in range(n - i):
                faces.append((ids[i][j], ids[i + 1][j], ids[i][j + 1]))
                if i + j + 1 < n:
                    faces.append((ids[i + 1][j], ids[i + 1][j + 1], ids[i][j + 1]))
    return points, faces


def tunnel(s, unit):
    voxels = {(x, y, z) for x in range(6) for y in range(6) for z in range(2) if not (2 <= x < 4 and 2 <= y < 4)}
    index, points, faces = {}, [], []

    def point(g):
        if g not in index:
            index[g] = len(points)
            points.append(tuple(unit * c / s for c in g))
        return index[g]

    for voxel in sorted(voxels):
        for axis in range(3):
            for sign in (-1, 1):
                nb = list(voxel)
                nb[axis] += sign
                if tuple(nb) in voxels:
                    continue
                u, w = (axis + 1) % 3, (axis + 2) % 3
                if sign < 0:
                    u, w = w, u
                base = [c * s for c in voxel]
                if sign > 0:
                    base[axis] += s
                for i in range(s):
                    for j in range(s):
                        def at(di, dj):
                            g = list(base)
                            g[u] += i + di
                            g[w] += j + dj
                            return point(tuple(g))
                        a, b, c, d = at(0, 0), at(1, 0), at(1, 1), at(0, 1)
                        faces += [(a, b, c), (a, c, d)]
    return points, faces


def patch(n, size):
    points = [(size * i / n, size * j / n, math.sin(size * i / n) * math.cos(0.7 * size * j / n))
              for j in range(n + 1) for i in range(n + 1)]
    faces = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            faces += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return points, faces


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    shape, out = argv[1], argv[2]
    options = dict(zip(argv[3::2], argv[4::2]))
    size = float(options.get("--size", 0)) or None
    if shape in ("sphere", "bumpy-sphere"):
        size = size or 100.0
        n = int(options.get("--n", 71))
        points, faces = geodesic(n, size / 2, size / 25 if shape == "bumpy-sphere" else 0.0)
    elif shape == "tunnel":
        points, faces = tunnel(int(options.get("--n", 4)), (size or 6.0) / 6)
    elif shape == "patch":
        points, faces = patch(int(options.get("--n", 40)), size or 10.0)
    else:
        sys.exit("ply_shapes.py: error: unknown shape '%s'" % shape)
    write_ply(out, points, faces)
    print(len(faces))


if __name__ == "__main__":
    main(sys.argv)
