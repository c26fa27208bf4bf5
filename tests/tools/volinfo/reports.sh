# The report of a small volume: every field of --json, the text form, stdin; errors with their codes.
. "$(dirname "$0")/../lib.sh"
printf 'NDims = 3\nDimSize = 4 3 2\nElementSpacing = 0.5 0.5 2\nOffset = 1 2 3\nElementType = MET_SHORT\nElementDataFile = LOCAL\n' >v.mha
"$PY" -c 'import struct,sys; sys.stdout.buffer.write(struct.pack("<24h", *[0,0,3,3, 0,7,7,0, 0,0,0,0, 3,0,0,0, 0,0,0,0, 0,0,0,-2]))' >>v.mha
dcm2vol v.mha --labels -o v.vdb -q  # -2 makes it look like a scan: force labels
volinfo v.vdb --json >v.json
for key in input format kind dimensions spacing origin direction voxels value_range stored_voxels memory_bytes \
           dense_bytes labels metadata seconds; do
  [ "$(json v.json "'$key' in j")" = True ] || fail "--json lacks $key"
done
[ "$(json v.json "sorted(j['labels'].items())")" = "[('-2', 1), ('3', 3), ('7', 2)]" ] || fail "labels: $(json v.json "j['labels']")"
[ "$(json v.json "[j['value_range']['min'], j['value_range']['max']]")" = "[-2.0, 7.0]" ] || fail "range: $(json v.json "j['value_range']")"
[ "$(json v.json "j['stored_voxels']")" = 6 ] || fail "stored voxels"
[ "$(json v.json "j['dense_bytes']")" = 96 ] || fail "dense bytes"
[ "$(json v.json "j['origin']")" = "[1.0, 2.0, 3.0]" ] || fail "origin"
volinfo v.vdb >v.txt
for text in "dimensions: 4 x 3 x 2" "spacing (mm): 0.5 0.5 2" "origin (mm): 1 2 3" "value range: -2 .. 7" "voxels per label:" "  7: 2"; do
  grep -qF "$text" v.txt || fail "text report lacks '$text': $(cat v.txt)"
done
volinfo - --json <v.vdb >stdin.json
[ "$(json stdin.json "j['labels']")" = "$(json v.json "j['labels']")" ] || fail "stdin differs"
volinfo v.mha --json >image.json
[ "$(json image.json "j['kind']")" = image ] || fail "automatic: negative values make an image"
volinfo v.mha --labels --json >labels.json
[ "$(json labels.json "j['labels']")" = "$(json v.json "j['labels']")" ] || fail "--labels"

expect_failure 2 '^volinfo: error: no such file or folder \(missing\.vdb\)$' volinfo missing.vdb
echo "not a volume" >fake.vdb
expect_failure 2 '^volinfo: error: not a VDB file \(no OpenVDB magic number\) \(fake\.vdb\)$' volinfo fake.vdb
expect_failure 2 '^volinfo: error: not a VDB file .*\(stdin\)$' volinfo - <v.mha
head -c 200 v.vdb >cut.vdb
expect_failure 2 '^volinfo: error: .*\(cut\.vdb\)$' volinfo cut.vdb
expect_failure 1 '^volinfo: error: --labels, --image, --frame and --series apply to non-VDB inputs' volinfo v.vdb --labels
no_files_except v.mha v.vdb v.json v.txt stdin.json image.json labels.json fake.vdb cut.vdb
