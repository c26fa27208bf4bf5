# Every failure: the contract's exit code, one line "vol2surf: error: WHAT (WHERE)", no output left,
# and an earlier output of the same name untouched.
. "$(dirname "$0")/../lib.sh"
VOLUMES="$(dirname "$0")/volumes.py"
"$PY" "$VOLUMES" spheres spheres.mha
dcm2vol spheres.mha --labels -o labels.vdb -q
"$PY" "$VOLUMES" field field.mha
dcm2vol field.mha --image -o image.vdb -q
vol2surf labels.vdb --label 3 -o ok.ply -q || fail "a valid volume was rejected"
rm ok.ply

# usage (1)
expect_failure 1 '^vol2surf: error: .*--frobnicate' vol2surf labels.vdb -o out.ply --frobnicate
expect_failure 1 '^vol2surf: error: .*(-o|output)' vol2surf labels.vdb
expect_failure 1 '^vol2surf: error: --label wants a whole number, got .x1.$' vol2surf labels.vdb --label x1 -o out.ply
expect_failure 1 '^vol2surf: error: --label 0 is the background, not a label$' vol2surf labels.vdb --label 0 -o out.ply
expect_failure 1 '^vol2surf: error: --iso wants a number, got .abc.$' vol2surf image.vdb --iso abc -o out.ply
expect_failure 1 '^vol2surf: error: --iso wants a number, got .nan.$' vol2surf image.vdb --iso nan -o out.ply
expect_failure 1 '^vol2surf: error: .*method' vol2surf labels.vdb --label 3 --method cubes -o out.ply
expect_failure 1 '^vol2surf: error: --adaptivity applies to --method vdb$' vol2surf labels.vdb --label 3 --adaptivity 0.5 -o out.ply
expect_failure 1 '^vol2surf: error: .*adaptivity.*1' vol2surf labels.vdb --label 3 --method vdb --adaptivity 2 -o out.ply
expect_failure 1 '^vol2surf: error: a labels volume needs --label \(labels present: 3, 5\) \(labels\.vdb\)$' vol2surf labels.vdb -o out.ply
expect_failure 1 '^vol2surf: error: an image needs --iso \(value range [0-9.e-]+ \.\. [0-9.]+\) \(image\.vdb\)$' vol2surf image.vdb -o out.ply
expect_failure 1 '^vol2surf: error: --method vdb needs the background 0 outside the surface' \
  vol2surf image.vdb --iso -1 --pad --method vdb -o out.ply

# bad input (2)
expect_failure 2 '^vol2surf: error: (no such file|cannot open).* \(missing\.vdb\)$' vol2surf missing.vdb -o out.ply
echo "not a volume" >fake.vdb
expect_failure 2 '^vol2surf: error: not a VDB file .*\(fake\.vdb\)$' vol2surf fake.vdb -o out.ply
expect_failure 2 '^vol2surf: error: not a VDB file .*\(stdin\)$' vol2surf - -o out.ply <spheres.mha
head -c 300 labels.vdb >cut.vdb
expect_failure 2 '^vol2surf: error: .*\(cut\.vdb\)$' vol2surf cut.vdb -o out.ply
# the label absent: named, with the labels present
expect_failure 2 '^vol2surf: error: label 7 is not in the volume \(labels present: 3, 5\) \(labels\.vdb\)$' \
  vol2surf labels.vdb --label 7 -o out.ply
# iso outside the value range
expect_failure 2 '^vol2surf: error: iso 1000 is outside the value range \([0-9.e-]+ \.\. [0-9.]+\): no voxel is inside \(image\.vdb\)$' \
  vol2surf image.vdb --iso 1000 -o out.ply
expect_failure 2 '^vol2surf: error: iso -5 is outside the value range \([0-9.e-]+ \.\. [0-9.]+\): every voxel is inside \(image\.vdb\)$' \
  vol2surf image.vdb --iso -5 -o out.ply
expect_failure 2 '^vol2surf: error: iso 1\.5 is outside the value range \(0 \.\. 1\) of a label.s indicator \(labels\.vdb\)$' \
  vol2surf labels.vdb --label 3 --iso 1.5 -o out.ply
# a .vdb whose only grid is neither float nor int32 (written by OpenVDB's Python bindings)
if "$PY" -c "import pyopenvdb" 2>/dev/null; then
  "$PY" -c '
import pyopenvdb as vdb
g = vdb.Vec3SGrid(); g.name = "velocity"; g.fill((0, 0, 0), (3, 3, 3), (1, 2, 3))
vdb.write("vector.vdb", grids=[g])'
  expect_failure 2 '^vol2surf: error: .*\(vector\.vdb\)$' vol2surf vector.vdb -o out.ply
  rm vector.vdb
else
  echo "pyopenvdb not installed: no test of a .vdb without a usable grid" >&2
fi

# output cannot be written (4); a failure leaves an earlier output untouched
expect_failure 4 '^vol2surf: error: .*nowhere/out\.ply' vol2surf labels.vdb --label 3 -o nowhere/out.ply
expect_failure 1 '^vol2surf: error: .*\.stl' vol2surf labels.vdb --label 3 -o out.stl
echo previous >out.ply
expect_failure 2 '^vol2surf: error: label 7 ' vol2surf labels.vdb --label 7 -o out.ply
[ "$(cat out.ply)" = previous ] || fail "out.ply was overwritten by a failed run"
rm out.ply
no_files_except spheres.mha labels.vdb field.mha image.vdb fake.vdb cut.vdb
