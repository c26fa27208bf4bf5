#!/usr/bin/python3
"""Surfaces with one planted defect each, as ASCII PLY, for surfcheck/surfrepair tests.

usage: defect_shapes.py KIND OUT.ply [--level N] [--size MM] [--region]

KIND (all from an icosphere of radius SIZE/2, default 10, subdivided LEVEL times, default 2,
unless said otherwise):
  sphere        clean
  torus         clean, genus 1 (shapes.py's torus at LEVEL - 2)
  hole          one face removed: 3 boundary edges
  flipped       one face reversed: 3 inconsistent edges
  fin           an extra triangle on one edge: 1 non-manifold edge, 2 boundary edges
  cones         two closed cones touching at their tips: 1 non-manifold vertex
  pushed        one vertex pushed through the far side: self-intersections
  duplicate     vertex 0 copied, and the faces of half its fan use the copy: 1 duplicate vertex
                and a slit of boundary edges (surfrepair merges it back)
  degenerate    one edge split on one side by its midpoint, closed by a zero-area triangle
  inside-out    every face reversed: a negative volume
  everything    hole + flipped + fin + duplicate + degenerate on one sphere, and a cone pair beside it
--region writes a per-face `region` property (1 for the first shell, 2 for the rest).
Prints the number of vertices and faces. Only the standard library is used.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shapes  # noqa: E402


def cone(apex, dz, n, r):
    points = [apex] + [(apex[0] + r * math.cos(2 * math.pi * i / n), apex[1] + r * math.sin(2 * math.pi * i / n),
                        apex[2] + dz) for i in range(n)] + [(apex[0], apex[1], apex[2] + dz)]
    centre = n + 1
    faces = []
    for i in range(n):
        a, b = 1 + i, 1 + (i + 1) % n
        faces += [(0, b, a), (centre, a, b)] if dz > 0 else [(0, a, b), (centre, b, a)]
    return points, faces


def cones(size, offset=(0.0, 0.0, 0.0)):
    up_p, up_f = cone(offset, size / 2, 16, size / 4)
    down_p, down_f = cone(offset, -size / 2, 16, size / 4)
    base = len(up_p) - 1  # down's apex (its vertex 0) is up's vertex 0
    points = up_p + down_p[1:]
    faces = up_f + [tuple(0 if v == 0 else v + base for v in f) for f in down_f]
    return points, faces


def plant(kind, points, faces, size):
    points, faces = list(points), list(faces)
    if kind in ("hole", "everything"):
        del faces[5]
    if kind in ("flipped", "everything"):
        a, b, c = faces[7]
        faces[7] = (b, a, c)
    if kind in ("fin", "everything"):
        a, b, c = faces[30]
        mid = [(points[a][i] + points[b][i]) / 2 for i in range(3)]
        n = math.sqrt(sum(x * x for x in mid))
        points.append(tuple(x * (1 + 0.3 * size / n) for x in mid))
        faces.append((a, b, len(points) - 1))
    if kind == "pushed":
        points[0] = tuple(-1.3 * x + d for x, d in zip(points[0], (0.037 * size, -0.021 * size, 0.013 * size)))
    if kind in ("duplicate", "everything"):
        points.append(points[0])
        fan = [i for i, f in enumerate(faces) if 0 in f]
        # Half of the fan, contiguous around the vertex, moves to the copy.
        ordered, current = [fan[0]], fan[0]
        while len(ordered) < len(fan):
            f = faces[current]
            nxt = f[(f.index(0) + 2) % 3]  # the fan's next face shares edge (0, nxt)
            current = next(i for i in fan if i not in ordered and nxt in faces[i])
            ordered.append(current)
        for i in ordered[: len(ordered) // 2]:
            faces[i] = tuple(len(points) - 1 if v == 0 else v for v in faces[i])
    if kind in ("degenerate", "everything"):
        # Split edge (a, b) of face k at its midpoint m: (a, b, c) -> (a, m, c), (m, b, c), and close
        # the slit on the other side with the flat triangle (b, m, a).
        k = 50
        a, b, c = faces[k]
        # a and b snapped to a 2^-20 mm grid, so that their midpoint is exact and exactly collinear.
        for v in (a, b):
            points[v] = tuple(round(x * 2 ** 20) / 2 ** 20 for x in points[v])
        points.append(tuple((points[a][i] + points[b][i]) / 2 for i in range(3)))
        m = len(points) - 1
        faces[k] = (a, m, c)
        faces += [(m, b, c), (b, m, a)]
    if kind == "inside-out":
        faces = [(a, c, b) for a, b, c in faces]
    return points, faces


def write_ply(path, points, faces, regions=None):
    with open(path, "w") as out:
        out.write("ply\nformat ascii 1.0\ncomment medmesh scripts/defect_shapes.py\n")
        out.write("element vertex %d\nproperty double x\nproperty double y\nproperty double z\n" % len(points))
        out.write("element face %d\nproperty list uchar int vertex_indices\n" % len(faces))
        if regions is not None:
            out.write("property int region\n")
        out.write("end_header\n")
        for p in points:
            out.write("%.17g %.17g %.17g\n" % p)
        for i, f in enumerate(faces):
            out.write("3 %d %d %d%s\n" % (f[0], f[1], f[2], "" if regions is None else " %d" % regions[i]))


def main(argv):
    kinds = ("sphere", "torus", "hole", "flipped", "fin", "cones", "pushed", "duplicate", "degenerate",
             "inside-out", "everything")
    if len(argv) < 3 or argv[1] not in kinds:
        sys.stderr.write(__doc__)
        return 1
    level, size, with_region = 2, 10.0, False
    args = argv[3:]
    while args:
        if args[0] == "--level":
            level, args = int(args[1]), args[2:]
        elif args[0] == "--size":
            size, args = float(args[1]), args[2:]
        elif args[0] == "--region":
            with_region, args = True, args[1:]
        else:
            sys.stderr.write("defect_shapes.py: error: unknown option %s\n" % args[0])
            return 1
    kind = argv[1]
    if kind == "torus":
        points, faces = shapes.torus(max(level - 2, 0), size / 2, size / 6)
    elif kind == "cones":
        points, faces = cones(size)
    else:
        points, faces = plant(kind, *shapes.icosphere(level, size / 2), size)
    first_shell_faces = len(faces)
    if kind == "everything":
        cp, cf = cones(size, (2 * size, 0.0, 0.0))
        base = len(points)
        points += cp
        faces += [tuple(v + base for v in f) for f in cf]
    regions = None
    if with_region:
        regions = [1 if i < first_shell_faces else 2 for i in range(len(faces))]
    write_ply(argv[2], [tuple(p) for p in points], faces, regions)
    print(len(points), len(faces))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
