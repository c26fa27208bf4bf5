#!/usr/bin/python3
"""Label volumes for the vol2tet tool tests, as MetaImage (.mha) files that dcm2vol reads.

usage: volumes.py KIND OUT.mha
  sphere   label 1 inside a sphere of radius 8 mm (centre off the lattice), 1 mm voxels; prints the
           volume of the voxel set's trilinear-indicator domain estimate: the analytic volume
  torus    label 2 inside a torus R 9, r 4; prints the analytic volume
  nested   label 1 inside radius 9, label 2 inside radius 5 (the core), spacing 1 1 1.2, origin off zero
  blobs    label 3: two separate balls (radius 4 and 3); label 6: one voxel
  sheet    label 4: a slab two voxels thick (k = 10, 11) of 30 x 30 voxels, and label 5 a ball beside it
  mask     image 0/255: a ball of radius 6 (a volseg mask)
  hollow   label 1 between radius 3 and 9 (a ball with a cavity); prints the analytic volume
  vessels  label 1: a one-voxel vessel (i = 3..26, j = k = 6) and a 2 x 2 one (j = 3..22) joined by a
           one-voxel bend; prints the voxel count
Only the standard library is used.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from mha import grid, write_mha  # noqa: E402


def main():
    kind, out = sys.argv[1], sys.argv[2]
    c = (12.3, 11.6, 11.2)
    if kind == "sphere":
        size = (25, 24, 23)
        write_mha(out, size, grid(size, lambda i, j, k: int(math.dist((i, j, k), c) <= 8)), "MET_SHORT")
        print(4 / 3 * math.pi * 8 ** 3)
    elif kind == "hollow":
        size = (25, 24, 23)
        write_mha(out, size, grid(size, lambda i, j, k: int(3 < math.dist((i, j, k), c) <= 9)), "MET_SHORT")
        print(4 / 3 * math.pi * (9 ** 3 - 3 ** 3))
    elif kind == "torus":
        size = (30, 30, 20)
        cc = (14.7, 14.4, 9.6)
        def inside(i, j, k):
            q = math.hypot(i - cc[0], j - cc[1]) - 9
            return 2 if math.hypot(q, k - cc[2]) <= 4 else 0
        write_mha(out, size, grid(size, inside), "MET_SHORT")
        print(2 * math.pi ** 2 * 9 * 4 ** 2)
    elif kind == "nested":
        size = (24, 24, 20)
        def label(i, j, k):
            r = math.dist((i, j, k * 1.2), (11.7, 11.4, 11.3))
            return 2 if r <= 5 else (1 if r <= 9 else 0)
        write_mha(out, size, grid(size, label), "MET_SHORT", (1, 1, 1.2), (-20.5, 3, 40.25))
    elif kind == "blobs":
        size = (30, 16, 16)
        def label(i, j, k):
            if math.dist((i, j, k), (7.2, 7.6, 7.4)) <= 4:
                return 3
            if math.dist((i, j, k), (20.3, 7.7, 7.5)) <= 3:
                return 3
            if (i, j, k) == (26, 12, 12):
                return 6
            return 0
        write_mha(out, size, grid(size, label), "MET_SHORT")
    elif kind == "sheet":
        size = (36, 36, 24)
        def label(i, j, k):
            if 3 <= i < 33 and 3 <= j < 33 and k in (10, 11):
                return 4
            if math.dist((i, j, k), (18, 18, 18)) <= 3.5:
                return 5
            return 0
        write_mha(out, size, grid(size, label), "MET_SHORT")
    elif kind == "vessels":
        size = (30, 26, 14)
        def label(i, j, k):
            thin = 3 <= i <= 26 and j == 6 and k == 6
            thick = 17 <= i <= 18 and 3 <= j <= 22 and 9 <= k <= 10
            bend = i == 17 and j == 6 and 7 <= k <= 8
            return 1 if thin or thick or bend else 0
        values = grid(size, label)
        write_mha(out, size, values, "MET_SHORT")
        print(sum(1 for v in values if v))
    elif kind == "mask":
        size = (18, 18, 18)
        write_mha(out, size, grid(size, lambda i, j, k: 255 if math.dist((i, j, k), (8.6, 8.5, 8.4)) <= 6 else 0),
                  "MET_UCHAR")
    else:
        sys.exit("unknown kind " + kind)


main()
