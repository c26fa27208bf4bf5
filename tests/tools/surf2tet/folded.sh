# A point make study used to lose: the frog's heart (label 6) decimated by quadric edge collapse
# to 0.95 folds over itself (3 pairs of faces intersect). surf2tet repairs the fold where it is,
# says so in one warning line and in the report, and meshes the surface: no inverted tets, and the
# volume of the surface as decimated within 0.1% (the fold is a few faces).
. "$(dirname "$0")/../lib.sh"
frog="$MEDMESH_SHARED/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "the frog is not in $frog"

dcm2vol "$frog" --labels -o frog.vdb -q
volseg frog.vdb --label 6 -o heart.vdb -q
vol2surf heart.vdb --method mc --pad -o mc.ply -q
surfdecimate mc.ply --method quadric --reduction 0.95 --preserve-topology -o dec.ply -q
surfsmooth dec.ply --method laplace --iterations 10 --lambda 0.01 --feature-angle 60 -o heart.ply -q
surfcheck heart.ply --json >check.json 2>/dev/null && fail "the decimated heart no longer intersects itself: the case is gone"
pairs=$(json check.json 'j["self_intersecting_pairs"]')

surf2tet heart.ply --switches pq1.414 -o heart --json >heart.json 2>heart.err || fail "surf2tet failed: $(cat heart.err)"
[ "$(wc -l <heart.err)" = 1 ] && grep -Eq "^surf2tet: warning: surface intersects itself: $pairs pairs .*; repaired there .* \(heart.ply\)$" heart.err ||
  fail "the repair was not said in one warning line: $(cat heart.err)"
[ "$(json heart.json 'j["self_intersection_repair"]["pairs_before"]')" = "$pairs" ] || fail "report: $(json heart.json 'j.get("self_intersection_repair")')"
tetquality heart --json >quality.json
[ "$(json quality.json 'j["inverted"] + j["degenerate"]')" = 0 ] || fail "inverted or degenerate tets"
volume=$(json quality.json 'j["volume"]["total"]')
near "$volume" "$(json check.json 'j["enclosed_volume"]')" "$(json check.json 'j["enclosed_volume"] * 1e-3')" ||
  fail "the mesh holds $volume mm^3, the decimated surface $(json check.json 'j["enclosed_volume"]')"
echo "heart at quadric 0.95: $pairs pairs repaired, $(json heart.json 'j["tets"]') tets, $volume mm^3"
