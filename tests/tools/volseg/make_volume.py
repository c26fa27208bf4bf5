# Writes the small test volumes of tests/tools/volseg as MetaImage (.mha), for dcm2vol:
#   labels.mha: 24 x 20 x 10 int16 labels: 1 = a 6x6x6 block, 2 = a 3x3x3 block, 3 = one voxel,
#               4 = two voxels touching at a corner only, 5 = a 4x4x4 slab with a 1-pixel hole in
#               each slice; 1 mm x 1 mm x 1.5 mm voxels
#   scan.mha:   the same extent as float32 "CT" values (background -1000, tissue 40..140)
import struct, sys

nx, ny, nz = 24, 20, 10
def label(i, j, k):
    if 2 <= i <= 7 and 2 <= j <= 7 and 2 <= k <= 7: return 1
    if 10 <= i <= 12 and 2 <= j <= 4 and 2 <= k <= 4: return 2
    if (i, j, k) == (20, 18, 8): return 3
    if (i, j, k) in ((20, 2, 2), (21, 3, 3)): return 4
    if 14 <= i <= 17 and 10 <= j <= 13 and 3 <= k <= 6 and (i, j) != (15, 11): return 5
    return 0

labels = [label(i, j, k) for k in range(nz) for j in range(ny) for i in range(nx)]
header = "NDims = 3\nDimSize = %d %d %d\nElementSpacing = 1 1 1.5\nOffset = -10 5 2\nElementType = %s\nElementDataFile = LOCAL\n"
with open("labels.mha", "wb") as f:
    f.write((header % (nx, ny, nz, "MET_SHORT")).encode())
    f.write(struct.pack("<%dh" % len(labels), *labels))
scan = [-1000.0 if l == 0 else 40.0 + 25 * l for l in labels]
with open("scan.mha", "wb") as f:
    f.write((header % (nx, ny, nz, "MET_FLOAT")).encode())
    f.write(struct.pack("<%df" % len(scan), *scan))
