# TetGen does not have the last word: the frog's heart (label 6) through the thesis' chain with
# DecimatePro at 0.8 (a point of make study's sweep) makes TetGen 1.5.0 fail an internal
# assertion (fillcavity). surf2tet survives it (TetGen runs in a child process), tries again
# ('M' first) and says so: a valid mesh of the surface's volume, the failed try in the report and
# one warning line. With --no-retry the failure is the contract's exit 3, one line, no output.
. "$(dirname "$0")/../lib.sh"
frog="$MEDMESH_SHARED/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in $frog"

dcm2vol "$frog" --labels -o frog.vdb -q
volseg frog.vdb --label 6 -o heart.vdb -q
vol2surf heart.vdb --pad -o mc.ply -q
surfdecimate mc.ply --method pro --reduction 0.8 --preserve-topology -o dec.ply -q
surfsmooth dec.ply --method laplace --iterations 10 --lambda 0.01 --feature-angle 60 -o heart.ply -q

expect_failure 3 '^surf2tet: error: tetgen failed: an internal check failed in fillcavity \(tetgen.cxx:[0-9]+\) \(heart.ply\)$' \
  surf2tet heart.ply --switches pq1.414 --no-retry -o once
[ ! -e once.node ] && [ ! -e once.ele ] && [ ! -e once.vtk ] || fail "an output was left behind"

surf2tet heart.ply --switches pq1.414 -o heart --json >heart.json 2>heart.err || fail "surf2tet failed: $(cat heart.err)"
[ "$(wc -l <heart.err)" = 1 ] && grep -Eq '^surf2tet: warning: tetgen failed \(an internal check failed in fillcavity .*\); meshed on try 2 with switches pq1.414zM \(heart.ply\)$' heart.err ||
  fail "the retry was not said in one warning line: $(cat heart.err)"
[ "$(json heart.json "[(a['switches'], 'failure' in a) for a in j['tetgen_attempts']]")" = "[('pq1.414z', True), ('pq1.414zM', False)]" ] ||
  fail "tries: $(json heart.json "j['tetgen_attempts']")"
[ "$(json heart.json "j['switches']")" = pq1.414zM ] || fail "the report's switches are not the ones that made the mesh"
tetquality heart --json >quality.json
[ "$(json quality.json 'j["inverted"] + j["degenerate"]')" = 0 ] || fail "inverted or degenerate tets"
near "$(json quality.json 'j["volume"]["total"]')" "$(json heart.json 'j["enclosed_volume"]')" \
  "$(json heart.json 'j["enclosed_volume"] * 1e-9')" || fail "tet volumes do not add up to the enclosed volume"
echo "heart at 0.8: $(json heart.json "j['tets']") tets on try 2 ($(json heart.json "j['tetgen_attempts'][0]['failure']") on try 1)"
