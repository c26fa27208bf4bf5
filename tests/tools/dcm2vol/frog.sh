# The thesis' labelled frog (MetaImage + zlib .zraw): dcm2vol then volinfo --json give the exact voxel
# count per tissue, spacing 1 1 1.5, sparse storage far below the dense size, the same bytes twice,
# and --crop keeps world positions.
. "$(dirname "$0")/../lib.sh"
frog="$MEDMESH_SHARED/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in $frog"

dcm2vol "$frog" -o frog.vdb --json >convert.json
[ "$(json convert.json "j['kind']")" = labels ] || fail "the frog is not read as labels"
[ "$(json convert.json "j['input_format']")" = MetaImage ] || fail "input format"
[ "$(json convert.json "j['dimensions']")" = "[500, 470, 136]" ] || fail "dimensions: $(json convert.json "j['dimensions']")"
[ "$(json convert.json "j['stored_bytes'] * 5 < j['dense_bytes']")" = True ] || fail "sparse storage is not small"
echo "frog: $(json convert.json "j['stored_voxels']") stored voxels, $(json convert.json "j['stored_bytes']") bytes stored, $(json convert.json "j['dense_bytes']") dense, $(json convert.json "j['seconds']") s"

volinfo frog.vdb --json >info.json
"$PY" - info.json <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
expected = {1: 35279, 2: 19172, 3: 38129, 4: 37146, 5: 16085, 6: 37030, 7: 27807, 8: 39181, 9: 51297,
            10: 204672, 11: 47626, 12: 24263, 13: 440722, 14: 3891, 15: 133880}
errors = ["label %d: %s voxels, expected %d" % (label, j["labels"].get(str(label)), count)
          for label, count in expected.items() if j["labels"].get(str(label)) != count]
if j["spacing"] != [1.0, 1.0, 1.5]: errors.append("spacing %s" % j["spacing"])
if j["dimensions"] != [500, 470, 136]: errors.append("dimensions %s" % j["dimensions"])
if j["stored_voxels"] != sum(j["labels"].values()): errors.append("stored voxels are not the labelled ones")
if not j["metadata"].get("provenance", "").startswith("medmesh "): errors.append("no provenance")
if errors: sys.exit("\n".join(errors))
PY
# volinfo on the MetaImage itself reports the same counts
volinfo "$frog" --json >direct.json
[ "$(json direct.json "j['labels']")" = "$(json info.json "j['labels']")" ] || fail "volinfo on the .mhd differs from the .vdb"

# deterministic: the same command gives the same bytes
cp frog.vdb first.vdb
dcm2vol "$frog" -o frog.vdb --json >/dev/null
cmp -s first.vdb frog.vdb || fail "two runs wrote different bytes"
# stdout, and volinfo from stdin
dcm2vol "$frog" -o - -q | volinfo - --json >stdin.json
[ "$(json stdin.json "j['labels']['13']")" = 440722 ] || fail "volinfo - (stdin) differs"

# --crop: inclusive ranges; voxel (0,0,0) of the crop sits at voxel (100,50,10) of the frog
dcm2vol "$frog" --crop 100:299,50:249,10: -o voi.vdb --json >voi.json
[ "$(json voi.json "j['dimensions']")" = "[200, 200, 126]" ] || fail "crop dimensions: $(json voi.json "j['dimensions']")"
volinfo voi.vdb --json >voi_info.json
[ "$(json voi_info.json "j['origin']")" = "[100.0, 50.0, 15.0]" ] || fail "crop origin: $(json voi_info.json "j['origin']")"
[ "$(json voi_info.json "sum(j['labels'].values()) <= sum(json.load(open('info.json'))['labels'].values())")" = True ] || fail "crop"
