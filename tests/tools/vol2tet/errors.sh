# Bad input and bad options: the contract's exit code, one line "vol2tet: error: WHAT (WHERE)", no output.
. "$(dirname "$0")/../lib.sh"
VOLUMES="$(dirname "$0")/volumes.py"
"$PY" "$VOLUMES" blobs blobs.mha
dcm2vol blobs.mha --labels -o labels.vdb -q
"$PY" "$VOLUMES" mask mask.mha
dcm2vol mask.mha --image -o mask.vdb -q
"$PY" -c '
import struct
size = (6, 5, 4)
header = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nDimSize = 6 5 4\nElementSpacing = 1 1 1\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n"
open("ct.mha", "wb").write(header.encode() + struct.pack("<120f", *[float(n % 7) * 10.5 for n in range(120)]))'
dcm2vol ct.mha --image -o ct.vdb -q

# usage (1)
expect_failure 1 '^vol2tet: error: a volume of several labels needs --label or --all-labels \(labels present: 3, 6\) \(labels\.vdb\)$' \
  vol2tet labels.vdb -o out
expect_failure 1 '^vol2tet: error: --label wants a whole number, got .x.$' vol2tet labels.vdb --label x -o out
expect_failure 1 '^vol2tet: error: --label 0 is the background' vol2tet labels.vdb --label 0 -o out
expect_failure 1 '^vol2tet: error: --all-labels and --label exclude each other$' vol2tet labels.vdb --label 3 --all-labels -o out
# Every range is checked in one place (the library), and says what it is and what was given.
expect_failure 1 '^vol2tet: error: cell size must be a positive number of millimetres \(0 = from the element size\), got -1$' vol2tet labels.vdb --label 3 --cell-size -1 -o out
expect_failure 1 '^vol2tet: error: --cell-size wants a number, got .x.$' vol2tet labels.vdb --label 3 --cell-size x -o out
expect_failure 1 '^vol2tet: error: cell size of label 3 must be a positive number of millimetres, got -2$' vol2tet labels.vdb --label 3 --cell-size 3=-2 -o out
expect_failure 1 '^vol2tet: error: a cell size is given for label 6, which is not selected' vol2tet labels.vdb --label 3 --cell-size 6=2 -o out
expect_failure 1 '^vol2tet: error: facet size must be a positive number of millimetres \(0 = from the element size\), got -1$' vol2tet labels.vdb --label 3 --facet-size -1 -o out
expect_failure 1 '^vol2tet: error: facet distance must be a positive number of millimetres \(0 = from the element size\), got -1$' vol2tet labels.vdb --label 3 --facet-distance -1 -o out
expect_failure 1 '^vol2tet: error: element size must be a positive number of voxels, got 0$' vol2tet labels.vdb --label 3 --size 0 -o out
expect_failure 1 '^vol2tet: error: facet angle must be in \(0, 30\] degrees, got 40$' vol2tet labels.vdb --label 3 --facet-angle 40 -o out
expect_failure 1 '^vol2tet: error: facet angle must be in \(0, 30\] degrees, got 0$' vol2tet labels.vdb --label 3 --facet-angle 0 -o out
expect_failure 1 '^vol2tet: error: minimum dihedral angle must be in \[0, 60\] degrees, got 61$' vol2tet labels.vdb --label 3 --min-dihedral 61 -o out
expect_failure 1 '^vol2tet: error: maximum dihedral angle must be in \[90, 180\] degrees \(0 = 180 - the minimum\), got 80$' vol2tet labels.vdb --label 3 --max-dihedral 80 -o out
expect_failure 1 '^vol2tet: error: tries must be at least 1, got 0$' vol2tet labels.vdb --label 3 --tries 0 -o out
expect_failure 1 '^vol2tet: error: --max-tets: must be at least 0, got -5$' vol2tet labels.vdb --label 3 --max-tets -5 -o out
expect_failure 1 '^vol2tet: error: --perturb wants angles' vol2tet labels.vdb --label 3 --perturb 10,x -o out
expect_failure 1 '^vol2tet: error: perturbation bounds must be in \[0, 70\) degrees, got 75$' vol2tet labels.vdb --label 3 --perturb 10,75 -o out
expect_failure 1 '^vol2tet: error: .*stdout' vol2tet labels.vdb --label 3 -o -

# bad input (2)
expect_failure 2 '^vol2tet: error: label 7 is not in the volume \(labels present: 3, 6\) \(labels\.vdb\)$' vol2tet labels.vdb --label 7 -o out
expect_failure 2 '^vol2tet: error: label 7 is not in the volume' vol2tet labels.vdb --label 3,7 -o out
expect_failure 2 "^vol2tet: error: the volume holds an image, neither a 'labels' grid nor a 0/255 mask \(ct\.vdb\)$" vol2tet ct.vdb -o out
expect_failure 2 '^vol2tet: error: (no such file|cannot open).*\(missing\.vdb\)$' vol2tet missing.vdb -o out
echo "not a volume" >fake.vdb
expect_failure 2 '^vol2tet: error: not a VDB file .*\(fake\.vdb\)$' vol2tet fake.vdb -o out

# output (4), and an earlier output untouched by a failed run
expect_failure 4 '^vol2tet: error: .*nowhere/out' vol2tet labels.vdb --label 3 -o nowhere/out
echo previous >out.node
expect_failure 2 '^vol2tet: error: label 7 ' vol2tet labels.vdb --label 7 -o out
[ "$(cat out.node)" = previous ] || fail "out.node was overwritten by a failed run"
rm out.node
no_files_except blobs.mha labels.vdb mask.mha mask.vdb ct.mha ct.vdb fake.vdb

# a mask (volseg's 0/255) is label 1
vol2tet mask.vdb -o mask --json >mask.json
[ "$(json mask.json "(j['mask'], list(j['labels'].keys()), j['labels']['1']['components_meshed'])")" = "(True, ['1'], 1)" ] ||
  fail "mask: $(json mask.json "(j['mask'], j['labels'])")"
