#!/usr/bin/python3
"""Independent checks of multi-material surfaces and tet meshes, for the tool tests.

usage:
  multi_check.py surface SURFACE.ply          ASCII PLY with per-face region/region2: prints JSON with
      per-label volume (divergence theorem), triangles, unmatched directed edges (a label's boundary
      must use every edge as often in both directions: closed and consistently oriented), duplicate
      triangles, junction edges (three or more faces), junction vertices and junction corners
      (vertices on one or three or more junction edges) with their positions
  multi_check.py vtk VOLUME.mha               per label, the volume of VTK's discrete flying edges
      surface (vtkDiscreteFlyingEdges3D at the label, vtkMassProperties), as JSON
  multi_check.py tets BASENAME VOLUME.mha     a TetGen mesh with regions (.node/.ele/.face, 0- or
      1-based): per region volume, the share of the volume in tets whose centroid's voxel holds their region, the
      tets deep inside one label (every voxel within one voxel of the centroid's holds it) whose
      region differs, faces whose tets are not one of the marker's label (boundary) or two of
      different labels one of which is the marker's, and faces whose normal does not point into a
      tet of the marker's region
"""
import collections
import json
import math
import sys


def read_ascii_ply(path):
    with open(path) as f:
        lines = f.read().split("\n")
    n = 0
    elements = []
    while lines[n] != "end_header":
        words = lines[n].split()
        if words and words[0] == "element":
            elements.append([words[1], int(words[2]), []])
        elif words and words[0] == "property":
            elements[-1][2].append(words[-1])
        n += 1
    n += 1
    points, faces, region, region2 = [], [], [], []
    for name, count, props in elements:
        for _ in range(count):
            words = lines[n].split()
            n += 1
            if name == "vertex":
                values = dict(zip(props, words))
                points.append((float(values["x"]), float(values["y"]), float(values["z"])))
            elif name == "face":
                k = int(words[0])
                faces.append(tuple(int(w) for w in words[1:1 + k]))
                rest = dict(zip([p for p in props if p not in ("vertex_indices", "vertex_index")], words[1 + k:]))
                region.append(int(rest.get("region", 0)))
                region2.append(int(rest.get("region2", 0)))
    return points, faces, region, region2


def junction_curves(points, faces, region, region2, junction, degree):
    """Each junction curve as [its two end corners (sorted positions), the region pairs of its sheets];
    a closed curve without corners as [None, its sheets]; sorted. Decimating or smoothing along a
    curve keeps this list."""
    pairs_on_edge = collections.defaultdict(list)
    for f, (a, b, c) in enumerate(faces):
        for u, v in ((a, b), (b, c), (c, a)):
            pairs_on_edge[(min(u, v), max(u, v))].append([region[f], region2[f]])
    around = collections.defaultdict(list)
    for u, v in junction:
        around[u].append(v)
        around[v].append(u)
    done, curves = set(), []
    def walk(start, first):
        path, previous, here = [start], start, first
        while degree[here] == 2 and here != start:
            path.append(here)
            previous, here = here, next(w for w in around[here] if w != previous)
        path.append(here)
        return path
    for start in sorted(v for v, n in degree.items() if n != 2) + sorted(v for v, n in degree.items() if n == 2):
        for first in around[start]:
            edge = (min(start, first), max(start, first))
            if edge in done:
                continue
            path = walk(start, first)
            for u, v in zip(path, path[1:]):
                done.add((min(u, v), max(u, v)))
            sheets = sorted(pairs_on_edge[edge])
            is_closed = degree[start] == 2
            ends = None if is_closed else sorted([round(c, 6) for c in points[path[0]]] + [round(c, 6) for c in points[path[-1]]])
            curves.append([ends, sheets])
    return sorted(curves, key=json.dumps)


def surface(path):
    points, faces, region, region2 = read_ascii_ply(path)
    volume = collections.defaultdict(float)
    triangles = collections.Counter()
    directed = collections.defaultdict(collections.Counter)
    edges = collections.Counter()
    for f, (a, b, c) in enumerate(faces):
        pa, pb, pc = points[a], points[b], points[c]
        six_v = (pa[0] * (pb[1] * pc[2] - pb[2] * pc[1]) - pa[1] * (pb[0] * pc[2] - pb[2] * pc[0]) +
                 pa[2] * (pb[0] * pc[1] - pb[1] * pc[0]))
        for label, sign, loop in ((region[f], 1, (a, b, c)), (region2[f], -1, (a, c, b))):
            if label == 0:
                continue
            volume[label] += sign * six_v / 6
            triangles[label] += 1
            for u, v in zip(loop, loop[1:] + loop[:1]):
                directed[label][(u, v)] += 1
        for u, v in ((a, b), (b, c), (c, a)):
            edges[(min(u, v), max(u, v))] += 1
    unmatched = {str(label): sum(abs(n - d[(v, u)]) for (u, v), n in d.items()) for label, d in directed.items()}
    duplicates = sum(n - 1 for n in collections.Counter(tuple(sorted(t)) for t in faces).values() if n > 1)
    junction = [e for e, n in edges.items() if n >= 3]
    degree = collections.Counter(v for e in junction for v in e)
    corners = sorted([round(c, 6) for c in points[v]] for v, n in degree.items() if n != 2)
    print(json.dumps({"junction_curves": junction_curves(points, faces, region, region2, junction, degree),"volume": {str(k): v for k, v in sorted(volume.items())},
                      "triangles": {str(k): v for k, v in sorted(triangles.items())},
                      "faces": len(faces), "unmatched_edges": unmatched, "duplicate_triangles": duplicates,
                      "junction_edges": len(junction), "junction_corners": len(corners), "corner_points": corners,
                      "junction_vertices": len(degree)}))


def read_labels(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkMetaImageReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    nx, ny, nz = image.GetDimensions()
    labels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(nz, ny, nx)
    return reader, image, labels


def vtk_volumes(path):
    import vtk
    reader, image, labels = read_labels(path)
    result = {}
    for label in sorted(set(int(v) for v in labels.ravel()) - {0}):
        mc = vtk.vtkDiscreteFlyingEdges3D()
        mc.SetInputConnection(reader.GetOutputPort())
        mc.SetValue(0, label)
        mass = vtk.vtkMassProperties()
        tri = vtk.vtkTriangleFilter()
        tri.SetInputConnection(mc.GetOutputPort())
        mass.SetInputConnection(tri.GetOutputPort())
        mass.Update()
        result[str(label)] = mass.GetVolume()
    print(json.dumps(result))


def read_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                rows.append(line)
    return rows


def tets(basename, mha):
    import numpy as np
    _, image, labels = read_labels(mha)
    origin, spacing = image.GetOrigin(), image.GetSpacing()
    node = read_table(basename + ".node")
    n_points = int(node[0][0])
    first = int(node[1][0])
    points = np.array([[float(w) for w in row[1:4]] for row in node[1:1 + n_points]])
    ele = read_table(basename + ".ele")
    n_tets, corners, n_attr = (int(w) for w in ele[0][:3])
    tet = np.array([[int(w) - first for w in row[1:5]] for row in ele[1:1 + n_tets]])
    region = np.array([float(row[5]) for row in ele[1:1 + n_tets]]) if n_attr else np.zeros(n_tets)
    p = points[tet]
    six_v = np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))
    centroid = p.mean(axis=1)
    index = np.rint((centroid - np.array(origin)) / np.array(spacing)).astype(int)
    index = np.clip(index, 0, np.array(labels.shape[::-1]) - 1)
    at = labels[index[:, 2], index[:, 1], index[:, 0]]
    padded = np.pad(labels, 1)
    deep = np.ones(n_tets, dtype=bool)
    for dk in (-1, 0, 1):
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                deep &= padded[index[:, 2] + 1 + dk, index[:, 1] + 1 + dj, index[:, 0] + 1 + di] == at
    face_rows = read_table(basename + ".face")
    n_faces = int(face_rows[0][0])
    faces = np.array([[int(w) - first for w in row[1:4]] for row in face_rows[1:1 + n_faces]])
    marker = np.array([float(row[4]) for row in face_rows[1:1 + n_faces]])
    # Every tet face by its sorted corners as one integer key; the .face rows found among them.
    key = lambda corners: (corners[:, 0] * n_points + corners[:, 1]) * n_points + corners[:, 2]
    tet_faces = np.sort(np.concatenate([tet[:, [1, 2, 3]], tet[:, [0, 2, 3]], tet[:, [0, 1, 3]], tet[:, [0, 1, 2]]]), axis=1)
    tet_of = np.tile(np.arange(n_tets), 4)
    keys = key(tet_faces)
    order = np.argsort(keys, kind="stable")
    keys, tet_of = keys[order], tet_of[order]
    wanted = key(np.sort(faces, axis=1))
    lo, hi = np.searchsorted(keys, wanted, "left"), np.searchsorted(keys, wanted, "right")
    count = hi - lo
    t1 = tet_of[np.minimum(lo, len(keys) - 1)]
    t2 = tet_of[np.minimum(lo + 1, len(keys) - 1)]
    r1, r2 = region[t1], np.where(count == 2, region[t2], np.nan)
    ok = ((count == 1) & (r1 == marker)) | ((count == 2) & (r1 != r2) & ((r1 == marker) | (r2 == marker)))
    wrong_tets = int((~ok).sum())
    interface = int((count == 2).sum())
    into = np.where(r1 == marker, t1, t2)
    normal = np.cross(points[faces[:, 1]] - points[faces[:, 0]], points[faces[:, 2]] - points[faces[:, 0]])
    wrong_normal = int(((np.einsum("ij,ij->i", normal, centroid[into] - points[faces[:, 0]]) <= 0) | ~ok).sum())
    volumes = collections.defaultdict(float)
    for r, v in zip(region, six_v / 6):
        volumes[str(int(r))] += v
    print(json.dumps({"tets": int(n_tets), "negative_tets": int((six_v <= 0).sum()),
                      "region_volume": dict(sorted(volumes.items())),
                      "label_agreement": float((np.abs(six_v) * (at == region)).sum() / np.abs(six_v).sum()),
                      "deep_tets": int(deep.sum()), "deep_mismatches": int((deep & (at != region)).sum()),
                      "faces": n_faces, "interface_faces": interface, "faces_wrong_tets": wrong_tets,
                      "faces_wrong_normal": wrong_normal}))


if __name__ == "__main__":
    if sys.argv[1] == "surface":
        surface(sys.argv[2])
    elif sys.argv[1] == "vtk":
        vtk_volumes(sys.argv[2])
    elif sys.argv[1] == "tets":
        tets(sys.argv[2], sys.argv[3])
    else:
        sys.exit("unknown command " + sys.argv[1])
