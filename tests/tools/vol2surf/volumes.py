#!/usr/bin/python3
"""Test volumes for the vol2surf tool tests, as MetaImage (.mha) files that dcm2vol reads.

usage: volumes.py KIND OUT.mha [options]
  sphere   labels: 1 inside a sphere of radius 12 mm (centre off the lattice), 1 mm voxels; prints
           the analytic volume
  torus    labels: 2 inside a torus R 12, r 5; prints the analytic volume
  spheres  labels: 3 and 5, two spheres apart, spacing 0.8 0.9 1.2 and an origin off zero
  mask     image 0/255: a box that touches the border at i = 0
  field    image: a smooth float field (sum of Gaussians, 0 .. ~100), spacing 0.8 1.1 1.5
  flipped  OUT.nrrd: the sphere's labels with a left-handed grid (k runs down, 1.5 mm apart)
Only the standard library is used.
"""
import math
import random
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from mha import grid, write_mha  # noqa: E402


def main():
    kind, out = sys.argv[1], sys.argv[2]
    c = (20.3, 19.6, 18.2)
    if kind == "sphere":
        size = (40, 40, 37)
        write_mha(out, size, grid(size, lambda i, j, k: int(math.dist((i, j, k), c) <= 12)), "MET_SHORT")
        print(4 / 3 * math.pi * 12 ** 3)
    elif kind == "torus":
        size = (40, 40, 37)
        def inside(i, j, k):
            q = math.hypot(i - c[0], j - c[1]) - 12
            return 2 if math.hypot(q, k - c[2]) <= 5 else 0
        write_mha(out, size, grid(size, inside), "MET_SHORT")
        print(2 * math.pi ** 2 * 12 * 5 ** 2)
    elif kind == "spheres":
        size = (30, 26, 22)
        def label(i, j, k):
            if math.dist((i * 0.8, j * 0.9, k * 1.2), (7, 11, 13)) <= 5.5:
                return 3
            if math.dist((i * 0.8, j * 0.9, k * 1.2), (17, 12, 12)) <= 4:
                return 5
            return 0
        write_mha(out, size, grid(size, label), "MET_SHORT", (0.8, 0.9, 1.2), (-12.5, 40, 7.25))
    elif kind == "mask":
        size = (12, 10, 9)
        write_mha(out, size, grid(size, lambda i, j, k: 255 if i < 5 and 2 <= j < 8 and 2 <= k < 7 else 0), "MET_UCHAR")
    elif kind == "field":
        rng = random.Random(1)
        blobs = [(rng.uniform(0, 40), rng.uniform(0, 36), rng.uniform(0, 30), rng.uniform(2, 6)) for _ in range(12)]
        size = (40, 36, 30)
        def value(i, j, k):
            return sum(100 * math.exp(-((i - x) ** 2 + (j - y) ** 2 + (k - z) ** 2) / (s * s)) for x, y, z, s in blobs)
        write_mha(out, size, grid(size, value), "MET_FLOAT", (0.8, 1.1, 1.5), (-3, 5, 10.5))
    elif kind == "flipped":
        size = (40, 40, 37)
        values = grid(size, lambda i, j, k: int(math.dist((i, j, k), c) <= 12))
        header = ("NRRD0004\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: %d %d %d\n"
                  "space directions: (1,0,0) (0,1,0) (0,0,-1.5)\nendian: little\nencoding: raw\n"
                  "space origin: (5,-3,60)\n\n") % size
        with open(out, "wb") as f:
            f.write(header.encode() + struct.pack("<%dh" % len(values), *values))
    else:
        sys.exit("unknown kind " + kind)


main()
