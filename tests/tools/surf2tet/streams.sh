# stdout carries only the report (one JSON object with --json), TetGen's log goes to stderr with -v
# only; the same input and options give the same bytes; a PLY can come on stdin.
. "$(dirname "$0")/../lib.sh"

"$PY" "$SHAPES" sphere sphere.ply --level 2 >/dev/null

surf2tet sphere.ply -o a --json >a.json 2>a.err || fail "surf2tet failed"
"$PY" -c 'import json,sys; json.load(open("a.json"))' || fail "stdout is not one JSON object: $(head -c 300 a.json)"
[ ! -s a.err ] || fail "stderr without -v: $(cat a.err)"

surf2tet sphere.ply -o b --json -v >b.json 2>b.err || fail "surf2tet -v failed"
"$PY" -c 'import json,sys; json.load(open("b.json"))' || fail "-v spoils stdout: $(head -c 300 b.json)"
grep -q "Delaunizing vertices" b.err || fail "-v does not show TetGen's log on stderr"
grep -q "Mesh tetrahedra: $(json a.json 'j["tets"]')" b.err || fail "TetGen's statistics missing from -v"
! grep -q "Delaunizing" b.json || fail "TetGen's log reached stdout"

surf2tet sphere.ply -o c -q >c.out 2>c.err || fail "surf2tet -q failed"
[ ! -s c.out ] && [ ! -s c.err ] || fail "-q printed something: $(cat c.out c.err)"
surf2tet sphere.ply -o d >d.txt || fail "surf2tet failed"
grep -q "^tets: $(json a.json 'j["tets"]')$" d.txt || fail "text report: $(cat d.txt)"

# Determinism: a second run of the same command writes the same bytes.
mkdir one two
(cd one && surf2tet ../sphere.ply -o m -q --switches pq1.2a1)
(cd two && surf2tet ../sphere.ply -o m -q --switches pq1.2a1)
for ext in node ele face vtk; do cmp -s "one/m.$ext" "two/m.$ext" || fail "m.$ext differs between two runs"; done
# --threads changes nothing but the provenance (TetGen's comment lines, VTK's title line)
(cd two && surf2tet ../sphere.ply -o m -q --switches pq1.2a1 --threads 1)
for ext in node ele face; do
  cmp -s <(grep -v '^#' "one/m.$ext") <(grep -v '^#' "two/m.$ext") || fail "m.$ext differs with --threads 1"
done
cmp -s <(tail -n +3 one/m.vtk) <(tail -n +3 two/m.vtk) || fail "m.vtk differs with --threads 1"

# stdin (binary or ASCII PLY, recognised by its magic bytes)
surf2tet - -o e --json <sphere.ply >e.json || fail "surf2tet from stdin failed"
[ "$(json e.json 'j["tets"]')" = "$(json a.json 'j["tets"]')" ] || fail "stdin gives another mesh"
[ "$(json e.json 'j["input"]')" = stdin ] || fail "stdin input named $(json e.json 'j["input"]')"

# --no-vtk, and the basename taken from a .vtk/.node name
surf2tet sphere.ply -o f.node -q --no-vtk
[ -f f.node ] && [ -f f.ele ] && [ -f f.face ] && [ ! -e f.vtk ] && [ ! -e f.node.node ] || fail "--no-vtk / basename: $(ls)"
