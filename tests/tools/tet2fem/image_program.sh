#!/usr/bin/env bash
# tet2fem links no image reader (OpenVDB and GDCM cost a run without --image about 30 MiB at
# start-up): its ELF needs neither library, and with --image it runs tet2fem-image from
# ../libexec/medmesh in its place. A tet2fem without that program beside it still writes decks,
# and with --image fails with one line naming the missing program (exit 3), leaving no output.
source "$MEDMESH_SOURCE_DIR/tests/tools/lib.sh"
require_program readelf
needed=$(readelf -d "$MEDMESH_BIN/tet2fem" | grep NEEDED || true)
echo "$needed" | grep -q 'libc\.so' || fail "readelf lists no libraries for tet2fem: $needed"
if echo "$needed" | grep -Eq 'openvdb|gdcm|libtbb'; then fail "tet2fem links an image reader: $needed"; fi
readelf -d "$MEDMESH_BIN/../libexec/medmesh/tet2fem-image" | grep -q 'libopenvdb' ||
  fail "tet2fem-image does not link OpenVDB, so it cannot be the program that reads --image"

tetgen_mesh cube "-pq1.414a4Q" >/dev/null
"$PY" - <<'PY'
import os, sys
sys.path.insert(0, os.path.join(os.environ["MEDMESH_SOURCE_DIR"], "tests", "tools"))
from mha import grid, write_mha
write_mha("ct.mha", (49, 49, 49), grid((49, 49, 49), lambda i, j, k: 500.0), "MET_FLOAT", (0.25,) * 3, (-1.0,) * 3)
PY
# Through the installed layout: the same report as tet2fem-image run directly.
tet2fem cube.1 --image ct.mha --density "0.1+0.001*HU" --modulus "1000*rho^2" -o via.inp --json >via.json
"$MEDMESH_BIN/../libexec/medmesh/tet2fem-image" cube.1 --image ct.mha --density "0.1+0.001*HU" \
  --modulus "1000*rho^2" -o direct.inp --json >direct.json
[ "$(json via.json 'j["image_materials"]["bins"]')" = "$(json direct.json 'j["image_materials"]["bins"]')" ] ||
  fail "tet2fem --image and tet2fem-image report different bins"
cmp -s <(grep -v '^\*\* medmesh' via.inp) <(grep -v '^\*\* medmesh' direct.inp) ||
  fail "tet2fem --image and tet2fem-image write different decks"
near "$(json via.json 'j["image_materials"]["bins"][0]["E"]')" 360 1e-6 || fail "E at 500 HU is not 1000*0.6^2"

# A lone copy of tet2fem: decks without --image, a clear error with it.
mkdir lone && cp "$MEDMESH_BIN/tet2fem" lone/
lone/tet2fem cube.1 -o lone.inp -q || fail "a tet2fem without tet2fem-image cannot write a plain deck"
grep -q '^\*ELEMENT, TYPE=C3D4' lone.inp || fail "the lone tet2fem's deck has no elements"
expect_failure 3 'tet2fem: error: --image needs .*/tet2fem-image, which cannot be run' \
  lone/tet2fem cube.1 --image ct.mha --density "0.1+0.001*HU" --modulus "1000*rho^2" -o lone2.inp
[ ! -e lone2.inp ] || fail "a failed --image run left lone2.inp"
