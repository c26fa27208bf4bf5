# Every failure: the contract's exit code, one line "volseg: error: WHAT (WHERE)", no output left,
# and an earlier output of the same name untouched.
. "$(dirname "$0")/../lib.sh"
"$PY" "$(dirname "$0")/make_volume.py"
dcm2vol labels.mha --labels -o labels.vdb -q
dcm2vol scan.mha --image -o scan.vdb -q
rm labels.mha scan.mha

# usage (1): bad step values, no step, steps that do not apply
expect_failure 1 '^volseg: error: no step given' volseg labels.vdb -o x.vdb
expect_failure 1 '^volseg: error: ' volseg labels.vdb --label 1
expect_failure 1 "^volseg: error: --gaussian wants SIGMA\[,RADIUS_FACTOR\], both > 0, got '0'$" volseg labels.vdb --label 1 --gaussian 0 -o x.vdb
expect_failure 1 "^volseg: error: --gaussian wants .*got '2,1,1'" volseg labels.vdb --label 1 --gaussian 2,1,1 -o x.vdb
expect_failure 1 "^volseg: error: --label wants whole-number labels .*got 'spleen'" volseg labels.vdb --label spleen -o x.vdb
expect_failure 1 "^volseg: error: --threshold range 5:1 is empty" volseg scan.vdb --threshold 5:1 -o x.vdb
expect_failure 1 "^volseg: error: --islands-2d wants an area of at least 1 pixel, got '0'" volseg labels.vdb --label 1 --islands-2d 0 -o x.vdb
expect_failure 1 "^volseg: error: --shrink wants whole factors" volseg labels.vdb --label 1 --shrink 2,2 -o x.vdb
expect_failure 1 "^volseg: error: --resample wants a voxel size in mm > 0, got '-1'" volseg labels.vdb --label 1 --resample=-1 -o x.vdb
expect_failure 1 "^volseg: error: --close wants a radius of at least 1 voxel" volseg labels.vdb --label 1 --close 0.5 -o x.vdb
expect_failure 1 '^volseg: error: --connectivity' volseg labels.vdb --label 1 --keep-largest --connectivity 8 -o x.vdb
expect_failure 1 '^volseg: error: --label needs a labels volume, this is an image' volseg scan.vdb --label 1 -o x.vdb
expect_failure 1 '^volseg: error: --close needs a mask' volseg labels.vdb --close 1 -o x.vdb
expect_failure 1 '^volseg: error: --shrink factor 30 is larger than the 24 voxels along i' volseg scan.vdb --shrink 30,1,1 -o x.vdb
expect_failure 1 '^volseg: error: --islands-2d on a labels volume needs --island-value' volseg labels.vdb --islands-2d 4 -o x.vdb

# bad input (2): missing, not a VDB, no usable grid, empty selections
expect_failure 2 '^volseg: error: cannot open file \(missing\.vdb\)$' volseg missing.vdb --label 1 -o x.vdb
echo "not a volume" >fake.vdb
expect_failure 2 '^volseg: error: not a VDB file \(no OpenVDB magic number\) \(fake\.vdb\)$' volseg fake.vdb --label 1 -o x.vdb
head -c 300 labels.vdb >cut.vdb
expect_failure 2 '^volseg: error: .*\(cut\.vdb\)$' volseg cut.vdb --label 1 -o x.vdb
expect_failure 2 '^volseg: error: label 7 is not in the volume; labels present: 0, 1, 2, 3, 4, 5 \(labels\.vdb\)$' \
  volseg labels.vdb --label 1,7 -o x.vdb
expect_failure 2 '^volseg: error: no voxel has a value in 500:600; the values range from -1000 to 165 \(scan\.vdb\)$' \
  volseg scan.vdb --threshold 500:600 -o x.vdb
if "$PY" -c "import pyopenvdb" 2>/dev/null; then
  "$PY" -c 'import pyopenvdb as vdb; g = vdb.Vec3SGrid(); g.name = "velocity"; g.fill((0, 0, 0), (3, 3, 3), (1, 2, 3)); vdb.write("vectors.vdb", [g])'
  expect_failure 2 '^volseg: error: unexpected grid type .*vec3s.* \(medmesh volumes are float, int32, int16, uint16 or uint8\) \(vectors\.vdb\)$' volseg vectors.vdb --label 1 -o x.vdb
  rm vectors.vdb
else
  echo "SKIP part: python3-openvdb is missing, no vector-grid file to try" >&2
fi

# output (4), and an earlier output is not touched by a failed run
expect_failure 4 '^volseg: error: .*no/such/folder/x\.vdb' volseg labels.vdb --label 1 -o no/such/folder/x.vdb
echo previous >x.vdb
expect_failure 2 '^volseg: error: label 9' volseg labels.vdb --label 9 -o x.vdb
[ "$(cat x.vdb)" = previous ] || fail "x.vdb was overwritten by a failed run"
rm x.vdb
no_files_except labels.vdb scan.vdb fake.vdb cut.vdb
