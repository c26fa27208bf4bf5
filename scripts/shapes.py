#!/usr/bin/python3
"""Analytic test shapes as TetGen .poly files (closed, outward-oriented triangle surfaces).

usage: shapes.py SHAPE OUT.poly|OUT.ply [--size MM] [--level N]

OUT.ply writes an ASCII PLY surface (what the tetgen program reads) instead of a .poly; region seeds
are then left out.

The shapes have known volumes, so meshes made of them can be checked:
  cube        side SIZE (default 10), volume SIZE^3
  sphere      icosphere of radius SIZE/2, subdivided LEVEL times (default 3); its volume is the
              polyhedron's, printed on stdout
  torus       major radius SIZE/2, minor SIZE/6, (16 * 2^LEVEL) x (8 * 2^LEVEL) quads split in two
  two-spheres a sphere of radius SIZE/2 inside one of radius SIZE, each with a region seed; the
              volume printed is the outer sphere's (the mesh fills it), then the inner one's
  hollow-sphere  the same two spheres, the inner one facing inward: a cavity (no seeds); the volume
              printed is the outer sphere's minus the inner one's
Bad surfaces, for error tests (volume printed as 0):
  crossed-cubes  two cubes of side SIZE overlapping by half in one surface: self-intersecting
  open-cube   the cube without its top face (two triangles): not closed
Only the standard library is used, so this runs on any python3.
"""
import math
import sys


def icosphere(level, radius, center=(0.0, 0.0, 0.0)):
    t = (1 + 5 ** 0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [tuple(c / math.sqrt(sum(x * x for x in v)) for c in v) for v in verts]
    for _ in range(level):
        cache = {}

        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = [(verts[a][i] + verts[b][i]) / 2 for i in range(3)]
                n = math.sqrt(sum(x * x for x in m))
                verts.append(tuple(x / n for x in m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    points = [tuple(center[i] + radius * v[i] for i in range(3)) for v in verts]
    return points, faces


def cube(size):
    s = size
    points = [(0, 0, 0), (s, 0, 0), (s, s, 0), (0, s, 0), (0, 0, s), (s, 0, s), (s, s, s), (0, s, s)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]
    return points, faces


def torus(level, big, small):
    nu, nv = 16 * 2 ** level, 8 * 2 ** level
    points = []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            r = big + small * math.cos(v)
            points.append((r * math.cos(u), r * math.sin(u), small * math.sin(v)))
    faces = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            faces += [(a, b, c), (a, c, d)]
    return points, faces


def volume(points, faces):
    total = 0.0
    for a, b, c in faces:
        p, q, r = points[a], points[b], points[c]
        total += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
                  + p[2] * (q[0] * r[1] - q[1] * r[0]))
    return total / 6


def write_poly(path, points, faces, regions=()):
    with open(path, "w") as out:
        out.write("# medmesh scripts/shapes.py\n%d 3 0 0\n" % len(points))
        for i, p in enumerate(points):
            out.write("%d %.17g %.17g %.17g\n" % (i + 1, p[0], p[1], p[2]))
        out.write("%d 0\n" % len(faces))
        for f in faces:
            out.write("1\n3 %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))
        out.write("0\n%d\n" % len(regions))
        for i, (seed, attribute) in enumerate(regions):
            out.write("%d %.17g %.17g %.17g %d -1\n" % (i + 1, seed[0], seed[1], seed[2], attribute))


def write_ply(path, points, faces):
    with open(path, "w") as out:
        out.write("ply\nformat ascii 1.0\ncomment medmesh scripts/shapes.py\nelement vertex %d\n"
                  "property double x\nproperty double y\nproperty double z\nelement face %d\n"
                  "property list uchar int vertex_indices\nend_header\n" % (len(points), len(faces)))
        for p in points:
            out.write("%.17g %.17g %.17g\n" % p)
        for f in faces:
            out.write("3 %d %d %d\n" % tuple(f))


def shifted(faces, offset):
    return [(a + offset, b + offset, c + offset) for a, b, c in faces]


def main(argv):
    shapes = ("cube", "sphere", "torus", "two-spheres", "hollow-sphere", "crossed-cubes", "open-cube")
    if len(argv) < 3 or argv[1] not in shapes:
        sys.stderr.write(__doc__)
        return 1
    size, level = 10.0, 3
    args = argv[3:]
    while args:
        if args[0] == "--size":
            size = float(args[1])
        elif args[0] == "--level":
            level = int(args[1])
        else:
            sys.stderr.write("shapes.py: error: unknown option %s\n" % args[0])
            return 1
        args = args[2:]
    regions = ()
    if argv[1] == "cube":
        points, faces = cube(size)
    elif argv[1] == "sphere":
        points, faces = icosphere(level, size / 2)
    elif argv[1] == "torus":
        points, faces = torus(level, size / 2, size / 6)
    elif argv[1] in ("two-spheres", "hollow-sphere"):
        inner_p, inner_f = icosphere(level, size / 2)
        outer_p, outer_f = icosphere(level, size)
        points = outer_p + inner_p
        if argv[1] == "hollow-sphere":
            inner_f = [(a, c, b) for a, b, c in inner_f]
        faces = outer_f + shifted(inner_f, len(outer_p))
        if argv[1] == "two-spheres":
            regions = (((0.0, 0.0, 0.0), 2), ((0.75 * size, 0.0, 0.0), 1))
    elif argv[1] == "crossed-cubes":
        points, faces = cube(size)
        other_p, other_f = cube(size)
        points = points + [(x + size / 2, y + size / 2, z + size / 2) for x, y, z in other_p]
        faces = faces + shifted(other_f, 8)
    else:
        points, faces = cube(size)
        faces = [f for f in faces if not all(points[i][2] == size for i in f)]
    if argv[2].endswith(".ply"):
        write_ply(argv[2], points, faces)
    else:
        write_poly(argv[2], points, faces, regions)
    if argv[1] == "two-spheres":
        print("%.17g %.17g" % (volume(outer_p, outer_f), volume(inner_p, inner_f)))
    elif argv[1] in ("crossed-cubes", "open-cube"):
        print("0")
    else:
        print("%.17g" % volume(points, faces))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
