#!/usr/bin/python3
"""How close any conforming multi-material surface can come to each label's own marching-cubes surface.

usage: multi_hausdorff_bound.py LABELS.mhd --bin BIN [--labels 1,2,...] [--limits 1=0.32,2=0.42 |
                                --single DIR --names 1=blood,2=brain,...] [--samples N] [--md OUT] [--json]

A multi-material surface gives every point one label. Where two labels A and B sit on opposite
corners of a lattice face whose other two corners hold other labels (A C B C or A C B D), their
own marching-cubes surfaces (vol2surf --label L --pad, what multi_report.py measures against) cut
the corners off and leave the middle of the face to no label. A conforming surface must give it
to one, and then some label's boundary lies away from its own surface. Precisely, for a surface
where
  (i) each voxel centre of a label lies inside that label's region, and
  (ii) no point of a lattice face whose four voxels all hold labels is background,
follow the face's diagonal from A's voxel centre to B's: the label changes from A to B, perhaps
through others, and each point where it changes from X to Y lies on the boundary of both, so the
Hausdorff distance of X's boundary to X's own surface (HD_X) is at least the distance of that point
to it, and the same for Y. Sampling the diagonal (distances to the surfaces computed exactly by
VTK's cell locator) and minimising over every sequence of labels and change points gives, per face:
  - geometric bound: no conforming surface has every label there within this distance of its own
    surface (the smallest possible largest HD_X);
  - with limits (the single-tissue chain's Hausdorff maxima): the least excess max_X (HD_X - limit_X)
    any conforming surface has; positive = the limits cannot all be met;
  - per tissue T: the least HD_T when every other label keeps its limit (inf when they cannot).
The sampling makes the bounds exact to about diagonal / samples (0.007 mm at 201 samples on 1 mm
voxels). Faces with a background corner are left out: a surface may keep A and B apart there by
background, as the single-label surfaces do. Prints JSON with --json, a table with --md.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import zlib

import numpy as np
import vtk
from vtk.util import numpy_support

TYPES = {"MET_UCHAR": np.uint8, "MET_CHAR": np.int8, "MET_USHORT": np.uint16, "MET_SHORT": np.int16,
         "MET_UINT": np.uint32, "MET_INT": np.int32}


def read_mhd(path):
    """The labels (array z, y, x), offset and spacing of a MetaImage volume."""
    header = {}
    with open(path) as f:
        for line in f:
            if "=" in line:
                key, value = line.split("=", 1)
                header[key.strip()] = value.strip()
    if header.get("NDims") != "3" or header.get("ElementType") not in TYPES:
        sys.exit("multi_hausdorff_bound: error: %s: a 3-D MetaImage of integer labels is needed" % path)
    if "TransformMatrix" in header and [float(x) for x in header["TransformMatrix"].split()] != [1, 0, 0, 0, 1, 0, 0, 0, 1]:
        sys.exit("multi_hausdorff_bound: error: %s: only axis-aligned volumes (TransformMatrix identity)" % path)
    if header.get("ElementNumberOfChannels", "1") != "1" or header.get("BinaryDataByteOrderMSB", "False") == "True":
        sys.exit("multi_hausdorff_bound: error: %s: one little-endian channel is needed" % path)
    data = open(os.path.join(os.path.dirname(path), header["ElementDataFile"]), "rb").read()
    if header.get("CompressedData") == "True":
        data = zlib.decompress(data)
    size = [int(x) for x in header["DimSize"].split()]
    labels = np.frombuffer(data, dtype=TYPES[header["ElementType"]]).reshape(size[2], size[1], size[0])
    offset = np.array([float(x) for x in header.get("Offset", header.get("Origin", "0 0 0")).split()])
    spacing = np.array([float(x) for x in header.get("ElementSpacing", "1 1 1").split()])
    return labels, offset, spacing


def contested_diagonals(labels):
    """(A voxel, B voxel) as (x, y, z) index pairs: opposite corners of a face whose four voxels all
    hold labels, A and B different from each other and from the face's other two corners."""
    found = []
    for axis in range(3):  # the face's normal, as x y z
        b, c = [a for a in range(3) if a != axis]
        arr = np.moveaxis(labels, [2 - axis, 2 - c, 2 - b], [0, 1, 2])  # (normal, c, b)
        corner = [arr[:, :-1, :-1], arr[:, :-1, 1:], arr[:, 1:, 1:], arr[:, 1:, :-1]]  # cyclic (b, c)
        steps = [(0, 0), (1, 0), (1, 1), (0, 1)]
        tissue = (corner[0] > 0) & (corner[1] > 0) & (corner[2] > 0) & (corner[3] > 0)
        for p, q in ((0, 2), (1, 3)):
            r, s = [n for n in range(4) if n not in (p, q)]
            mask = tissue & (corner[p] != corner[q])
            for u, w in ((p, r), (p, s), (q, r), (q, s)):
                mask &= corner[u] != corner[w]
            for n, cc, bb in zip(*np.nonzero(mask)):
                def index(step):
                    i = [0, 0, 0]
                    i[axis], i[b], i[c] = int(n), int(bb) + step[0], int(cc) + step[1]
                    return tuple(i)
                found.append((index(steps[p]), index(steps[q]), axis))
    return found


def read_ply(path):
    with open(path, "rb") as f:
        n_vertices = n_faces = 0
        while True:
            line = f.readline().decode().strip()
            if line.startswith("element vertex"):
                n_vertices = int(line.split()[2])
            elif line.startswith("element face"):
                n_faces = int(line.split()[2])
            elif line == "end_header":
                break
        points = np.frombuffer(f.read(12 * n_vertices), dtype="<f4").reshape(n_vertices, 3).astype(float)
        faces = np.frombuffer(f.read(13 * n_faces), dtype=[("n", "u1"), ("v", "<i4", 3)])["v"]
    return points, faces


def locator(points, faces):
    poly = vtk.vtkPolyData()
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(points, deep=True))
    poly.SetPoints(vtk_points)
    cells = np.hstack([np.full((len(faces), 1), 3, dtype=np.int64), faces.astype(np.int64)]).ravel()
    polys = vtk.vtkCellArray()
    polys.SetCells(len(faces), numpy_support.numpy_to_vtkIdTypeArray(cells, deep=True))
    poly.SetPolys(polys)
    loc = vtk.vtkStaticCellLocator()
    loc.SetDataSet(poly)
    loc.BuildLocator()
    return loc, poly


def distance(loc, p):
    closest, cell, sub, d2 = [0.0, 0.0, 0.0], vtk.mutable(0), vtk.mutable(0), vtk.mutable(0.0)
    loc.FindClosestPoint(list(p), closest, cell, sub, d2)
    return float(d2) ** 0.5


def minimax(cost, start, end):
    """The least, over label sequences from `start` at the first sample to `end` at the last, of
    the largest cost of a change: cost[k, x, y] for a change from x to y at sample k (inf: not
    allowed). -inf when the path needs no change of positive cost."""
    n = cost.shape[1]
    best = np.full(n, np.inf)
    best[start] = -np.inf
    for k in range(cost.shape[0]):
        for _ in range(n):
            step = np.maximum(best[:, None], cost[k]).min(axis=0)
            new = np.minimum(best, step)
            if np.array_equal(new, best):
                break
            best = new
    return float(best[end])


def finite(value):
    """JSON has no infinities: -inf (nothing forced) becomes null, inf (no way) the string "none possible"."""
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    if isinstance(value, float) and np.isinf(value):
        return None if value < 0 else "none possible"
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("volume")
    parser.add_argument("--bin", required=True, help="folder of dcm2vol and vol2surf")
    parser.add_argument("--labels", default="", help="the labels of the multi-material surface (default: those of --names, else all)")
    parser.add_argument("--limits", default="", help="L=mm,...: each label's Hausdorff limit")
    parser.add_argument("--single", help="single-tissue chain folder: limits from DIR/NAME/hausdorff.json")
    parser.add_argument("--names", default="", help="L=name,... for --single and the table")
    parser.add_argument("--samples", type=int, default=201)
    parser.add_argument("--md", help="write the per-tissue table here")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    labels, offset, spacing = read_mhd(args.volume)
    present = sorted(int(x) for x in np.unique(labels) if x != 0)
    names = dict((int(k), v) for k, v in (p.split("=") for p in args.names.split(",") if p))
    selected = [int(x) for x in args.labels.split(",") if x] or sorted(names) or present
    labels = np.where(np.isin(labels, selected), labels, 0)  # labels not selected are background
    limits = dict((int(k), float(v)) for k, v in (p.split("=") for p in args.limits.split(",") if p))
    if args.single:
        for label, name in names.items():
            report = os.path.join(args.single, name, "hausdorff.json")
            if os.path.exists(report):
                limits[label] = json.load(open(report))["symmetric"]["max"]

    diagonals = contested_diagonals(labels)
    nz, ny, nx = labels.shape
    candidates = []
    for a, b, axis in diagonals:
        lo = [max(0, min(a[d], b[d]) - 1) for d in range(3)]
        hi = [min((nx, ny, nz)[d] - 1, max(a[d], b[d]) + 1) for d in range(3)]
        near = labels[lo[2]:hi[2] + 1, lo[1]:hi[1] + 1, lo[0]:hi[0] + 1]
        candidates.append(sorted(int(x) for x in np.unique(near) if x != 0))
    involved = sorted(set(l for c in candidates for l in c))

    with tempfile.TemporaryDirectory() as work:
        vdb = os.path.join(work, "labels.vdb")
        subprocess.run([os.path.join(args.bin, "dcm2vol"), args.volume, "--labels", "-o", vdb, "-q"], check=True)
        locators = {}
        for label in involved:
            ply = os.path.join(work, "mc_%d.ply" % label)
            subprocess.run([os.path.join(args.bin, "vol2surf"), vdb, "--label", str(label), "--pad", "-o", ply, "-q"],
                           check=True)
            locators[label] = locator(*read_ply(ply))

    s = np.linspace(0.0, 1.0, args.samples)
    faces = []
    for (a, b, axis), cand in zip(diagonals, candidates):
        pa, pb = offset + spacing * np.array(a), offset + spacing * np.array(b)
        la, lb = int(labels[a[2], a[1], a[0]]), int(labels[b[2], b[1], b[0]])
        d = np.array([[distance(locators[l][0], pa + t * (pb - pa)) for l in cand] for t in s])  # (samples, labels)
        start, end = cand.index(la), cand.index(lb)
        pair = lambda e: np.maximum(e[:, :, None], e[:, None, :])
        geometric = minimax(pair(d), start, end)
        limit = np.array([limits.get(l, np.inf) for l in cand])
        excess = minimax(pair(d - limit), start, end) if limits else None
        per_tissue = {}
        for n, t in enumerate(cand):
            if t not in limits:
                continue
            others_ok = np.where(np.arange(len(cand)) == n, True, d <= limit)  # (samples, labels)
            own = np.where(np.arange(len(cand)) == n, d, -np.inf)
            cost = np.where(others_ok[:, :, None] & others_ok[:, None, :], pair(own), np.inf)
            per_tissue[t] = minimax(cost, start, end)
        contact = float(np.max(d[:, [start, end]], axis=1).min())
        faces.append({"labels": [la, lb], "near": cand, "normal_axis": "xyz"[axis], "from": list(a), "to": list(b),
                      "centre_mm": list(0.5 * (pa + pb)), "geometric_bound": geometric, "contact_bound": contact,
                      "excess_over_limits": excess, "per_tissue_bound": {str(k): v for k, v in per_tissue.items()}})

    tissues = []
    for label in selected:
        mine = [f for f in faces if label in f["labels"]]
        bounds = [f["per_tissue_bound"].get(str(label), -np.inf) for f in faces]
        bound = max([b for b in bounds if b > -np.inf], default=None)
        tissues.append({"label": label, "name": names.get(label, str(label)), "limit": limits.get(label),
                        "contested_faces": len(mine),
                        "geometric_bound": max([f["geometric_bound"] for f in mine], default=None),
                        "bound_if_others_keep_their_limits": bound})
    infeasible = [f for f in faces if f["excess_over_limits"] is not None and f["excess_over_limits"] > 0]
    worst = max(infeasible, key=lambda f: f["excess_over_limits"], default=None)
    result = {"volume": args.volume, "samples": args.samples, "contested_faces": len(faces),
              "faces_where_the_limits_cannot_all_be_met": len(infeasible),
              "largest_excess": worst["excess_over_limits"] if worst else 0.0, "worst_face": worst,
              "tissues": tissues, "faces": faces}

    if args.md:
        fmt = lambda v: "-" if v is None else ("inf" if v == np.inf else "%.3f" % v)
        with open(args.md, "w") as f:
            f.write("| tissue | label | contested faces | limit mm (single chain) | least HD max if the others keep "
                    "theirs | least largest HD among the labels there |\n|---|---|---|---|---|---|\n")
            for t in tissues:
                f.write("| %s | %d | %d | %s | %s | %s |\n" % (t["name"], t["label"], t["contested_faces"],
                                                             fmt(t["limit"]),
                                                             fmt(t["bound_if_others_keep_their_limits"]),
                                                             fmt(t["geometric_bound"])))
            f.write("\n%d contested faces; at %d no conforming surface keeps every label within its limit "
                    "(largest excess %.3f mm%s).\n" % (len(faces), len(infeasible), result["largest_excess"],
                                                       ", labels %d|%d at (%.1f, %.1f, %.1f) mm" % tuple(
                                                           worst["labels"] + worst["centre_mm"]) if worst else ""))
    if args.json:
        print(json.dumps(finite(result)))


if __name__ == "__main__":
    main()
