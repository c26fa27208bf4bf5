#!/usr/bin/python3
"""Checks a vol2tet mesh against its label volume, independently of medmesh's own code.

usage: check_mesh.py VOLUME.mha OUT
Reads VOLUME.mha (MET_SHORT labels, axis-aligned), OUT.node/.ele (TetGen, 1-based, region attribute)
and OUT.surf.ply (binary, float xyz, region/region2). Prints one JSON object:
  positive        every tet has a positive signed volume
  centroid_match  fraction of tets whose region equals the label CGAL's domain gives at the centroid
                  (of the 8 voxels around it, the label whose trilinear vote is largest, each voxel's
                  weight times its strength: thin voxels of labels at least 15% thin are stronger
                  by their convex edges, libcore/tetmesh/label_stages/label_function.h)
  nearest_match   fraction whose region equals the label of the voxel nearest to the centroid
  interface       for each pair (a, b) of regions: the triangles of OUT.surf.ply between them, and
                  whether they are exactly the faces shared by a tet of a and a tet of b, each once,
                  outward from the larger label
  boundary_ok     the triangles with region2 = 0 are exactly the tet faces on one tet only, each once,
                  outward (normal pointing away from its tet)
"""
import json
import math
import struct
import sys
from collections import Counter, defaultdict


def read_mha(path):
    data = open(path, "rb").read()
    end = data.index(b"ElementDataFile = LOCAL\n") + len(b"ElementDataFile = LOCAL\n")
    header = dict(line.split(" = ", 1) for line in data[:end].decode().splitlines())
    size = [int(v) for v in header["DimSize"].split()]
    spacing = [float(v) for v in header["ElementSpacing"].split()]
    offset = [float(v) for v in header.get("Offset", "0 0 0").split()]
    n = size[0] * size[1] * size[2]
    values = struct.unpack("<%dh" % n, data[end:end + 2 * n])
    return size, spacing, offset, values


def read_tetgen(base):
    def rows(path):
        return [line.split() for line in open(path) if line.strip() and not line.startswith("#")]
    node = rows(base + ".node")
    points = [tuple(map(float, r[1:4])) for r in node[1:]]
    ele = rows(base + ".ele")
    tets = [tuple(int(v) - 1 for v in r[1:5]) for r in ele[1:]]
    regions = [int(float(r[5])) for r in ele[1:]]
    return points, tets, regions


def read_ply(path):
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    nv = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in header if l.startswith("element face")).split()[2])
    at = end
    vertices = [struct.unpack_from("<3f", data, at + 12 * i) for i in range(nv)]
    at += 12 * nv
    faces = []
    for _ in range(nf):
        count, a, b, c, r, r2 = struct.unpack_from("<B5i", data, at)
        assert count == 3
        at += 1 + 20
        faces.append(((a, b, c), r, r2))
    return vertices, faces


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def main():
    size, spacing, offset, values = read_mha(sys.argv[1])
    base = sys.argv[2]

    def label(i, j, k):
        if 0 <= i < size[0] and 0 <= j < size[1] and 0 <= k < size[2]:
            return values[i + size[0] * (j + size[1] * k)]
        return 0

    # vol2tet's voxel strengths, computed here from their definition (all labels meshed).
    STRENGTH = {1: 1.25, 2: 1.4, 3: 1.55, 4: 1.63, 5: 1.7, 8: 1.95, 12: 2.4}
    GAIN, MIN_THIN_FRACTION = 1.6, 0.15

    def foreign(i, j, k):
        v = label(i, j, k)
        return [(label(i - (a == 0), j - (a == 1), k - (a == 2)) != v) + (label(i + (a == 0), j + (a == 1), k + (a == 2)) != v)
                for a in range(3)]

    def is_interior(i, j, k):
        return foreign(i, j, k) == [0, 0, 0]

    codes, voxels, thin = {}, Counter(), Counter()
    for k in range(size[2]):
        for j in range(size[1]):
            for i in range(size[0]):
                v = label(i, j, k)
                if v == 0:
                    continue
                voxels[v] += 1
                fx, fy, fz = foreign(i, j, k)
                if (fx, fy, fz) == (0, 0, 0):
                    continue
                if any(label(i + di, j + dj, k + dk) == v and is_interior(i + di, j + dj, k + dk)
                       for di in (-1, 0, 1) for dj in (-1, 0, 1) for dk in (-1, 0, 1)):
                    continue
                thin[v] += 1
                codes[(i, j, k)] = fx * fy + fy * fz + fz * fx
    strength = {ijk: 1 + GAIN * (STRENGTH[c] - 1) for ijk, c in codes.items()
                if c and thin[label(*ijk)] >= MIN_THIN_FRACTION * voxels[label(*ijk)]}

    def domain_label(p):
        u = [(p[a] - offset[a]) / spacing[a] for a in range(3)]
        base_ = [math.floor(x) for x in u]
        f = [u[a] - base_[a] for a in range(3)]
        weights = {}
        order = []
        for corner in range(8):
            d = (corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)
            l = label(base_[0] + d[0], base_[1] + d[1], base_[2] + d[2])
            w = strength.get((base_[0] + d[0], base_[1] + d[1], base_[2] + d[2]), 1.0)
            for a in range(3):
                w *= f[a] if d[a] else 1 - f[a]
            if l not in weights:
                weights[l] = 0.0
                order.append(l)
            weights[l] += w
        best = order[0]
        for l in order[1:]:
            if weights[l] > weights[best]:
                best = l
        return best

    points, tets, regions = read_tetgen(base)
    positive = True
    centroid_match = nearest_match = 0
    faces = defaultdict(list)  # sorted face -> [(tet, oriented face)]
    for t, (tet, region) in enumerate(zip(tets, regions)):
        p = [points[v] for v in tet]
        if dot(cross(sub(p[1], p[0]), sub(p[2], p[0])), sub(p[3], p[0])) <= 0:
            positive = False
        c = tuple(sum(q[a] for q in p) / 4 for a in range(3))
        centroid_match += domain_label(c) == region
        nearest_match += label(*[round((c[a] - offset[a]) / spacing[a]) for a in range(3)]) == region
        for opposite in range(4):
            face = tuple(tet[m] for m in range(4) if m != opposite)
            faces[tuple(sorted(face))].append((t, opposite))

    vertices, triangles = read_ply(base + ".surf.ply")
    # surface vertices are a subset of the mesh points (as 32-bit floats): match them by position,
    # on a 0.001 grid and its neighbouring cells (a float and its double may round to either side)
    index_of = {}
    for n, q in enumerate(points):
        index_of[tuple(round(x * 1000) for x in q)] = n

    def point_index(v):
        key = tuple(round(float(x) * 1000) for x in vertices[v])
        best, best_distance = None, 1e-3
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for dk in (-1, 0, 1):
                    n = index_of.get((key[0] + di, key[1] + dj, key[2] + dk))
                    if n is not None:
                        distance = max(abs(points[n][a] - float(vertices[v][a])) for a in range(3))
                        if distance < best_distance:
                            best, best_distance = n, distance
        if best is None:
            raise SystemExit("check_mesh: surface vertex %d at %s is not a mesh point" % (v, vertices[v]))
        return best
    surface = Counter()
    outward = True
    for (a, b, c), r, r2 in triangles:
        ids = tuple(point_index(v) for v in (a, b, c))
        key = tuple(sorted(ids))
        surface[(key, r, r2)] += 1
        owners = faces.get(key, [])
        inner = [t for t, _ in owners if regions[t] == r]
        if len(inner) != 1:
            outward = False
            continue
        t = inner[0]
        apex = next(v for v in tets[t] if v not in ids)
        n = cross(sub(points[ids[1]], points[ids[0]]), sub(points[ids[2]], points[ids[0]]))
        if dot(n, sub(points[apex], points[ids[0]])) >= 0:
            outward = False
    expected = Counter()
    for key, owners in faces.items():
        rs = sorted((regions[t] for t, _ in owners), reverse=True)
        if len(owners) == 1:
            expected[(key, rs[0], 0)] += 1
        elif rs[0] != rs[1]:
            expected[(key, rs[0], rs[1])] += 1
    pairs = sorted({(r, r2) for _, r, r2 in surface} | {(r, r2) for _, r, r2 in expected})
    interface = {}
    for r, r2 in pairs:
        got = Counter({k: v for k, v in surface.items() if k[1:] == (r, r2)})
        want = Counter({k: v for k, v in expected.items() if k[1:] == (r, r2)})
        interface["%d/%d" % (r, r2)] = {"triangles": sum(got.values()), "tet_faces": sum(want.values()),
                                        "match": got == want and all(v == 1 for v in got.values())}
    print(json.dumps({"tets": len(tets), "positive": positive, "outward": outward,
                      "centroid_match": centroid_match / len(tets), "nearest_match": nearest_match / len(tets),
                      "interface": interface}))


main()
