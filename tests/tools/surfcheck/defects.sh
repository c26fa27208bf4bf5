# Exit 0 on clean shapes, 3 on each planted defect, with the defect counted exactly in --json and
# named in the one stderr line; the text report goes to stdout either way.
. "$(dirname "$0")/../lib.sh"
DEFECTS="$MEDMESH_SOURCE_DIR/scripts/defect_shapes.py"

for clean in sphere torus; do
  "$PY" "$DEFECTS" $clean $clean.ply >/dev/null
  surfcheck $clean.ply --json >$clean.json 2>$clean.err || fail "$clean: exit $?, $(cat $clean.err)"
  [ ! -s $clean.err ] || fail "$clean: stderr not empty: $(cat $clean.err)"
  [ "$(json $clean.json 'j["is_clean"]')" = True ] || fail "$clean not clean"
done
[ "$(json sphere.json 'j["genus"]')" = 0 ] || fail "sphere genus $(json sphere.json 'j["genus"]')"
[ "$(json torus.json 'j["genus"]')" = 1 ] || fail "torus genus $(json torus.json 'j["genus"]')"
[ "$(json sphere.json 'j["shells"]')" = 1 ] || fail "sphere shells"
# The volume against the polyhedron's, computed by shapes.py's own formula.
expected=$("$PY" -c "import sys; sys.path.insert(0, '$MEDMESH_SOURCE_DIR/scripts'); import shapes; print(shapes.volume(*shapes.icosphere(2, 5.0)))")
near "$(json sphere.json 'j["enclosed_volume"]')" "$expected" 1e-9 || fail "sphere volume $(json sphere.json 'j["enclosed_volume"]') != $expected"

# KIND FIELD COUNT MESSAGE: the planted defect, its exact count, and the error line.
check_defect() {
  local kind=$1 field=$2 count=$3 message=$4
  "$PY" "$DEFECTS" $kind $kind.ply >/dev/null
  expect_failure 3 "^surfcheck: error: surface is not clean: .*$message.* \($kind\.ply\)$" surfcheck $kind.ply --json
  cp "$WORK/.out" $kind.json
  [ "$(json $kind.json "j['$field']")" = "$count" ] || fail "$kind: $field = $(json $kind.json "j['$field']"), expected $count"
  [ "$(json $kind.json 'j["is_clean"]')" = False ] || fail "$kind: reported clean"
  json $kind.json "[d['kind'] for d in j['defects']]" >$kind.kinds
}
check_defect hole boundary_edges 3 "3 boundary edges"
check_defect flipped inconsistent_edges 3 "3 inconsistently oriented edges"
check_defect fin non_manifold_edges 1 "1 non-manifold edge"
check_defect cones non_manifold_vertices 1 "1 non-manifold vertex"
check_defect degenerate degenerate_triangles 1 "1 degenerate triangle"
check_defect inside-out misoriented_shells 1 "1 inside-out shell"
check_defect pushed is_self_intersecting True "self-intersecting pairs"
[ "$(json pushed.json 'j["self_intersecting_pairs"] > 0')" = True ] || fail "pushed: no pairs"
[ "$(json pushed.json 'all(len(d["faces"]) == 2 for d in j["defects"] if d["kind"] == "self-intersection")')" = True ] \
  || fail "pushed: a self-intersection without its two faces"
grep -q "non-manifold edge" fin.kinds || fail "fin: defect not listed"
# A duplicate vertex alone is reported, not a failure; here its slit opens 4 boundary edges.
check_defect duplicate duplicate_vertices 1 "4 boundary edges"

# Skipping the costly test: no pairs, and said so.
surfcheck sphere.ply --no-self-intersections --json >skip.json || fail "--no-self-intersections on a clean sphere failed"
[ "$(json skip.json 'j["self_intersections_checked"]')" = False ] || fail "self_intersections_checked not false"
[ "$(json skip.json 'j["is_self_intersecting"]')" = None ] || fail "is_self_intersecting not null when skipped"
# The pushed sphere is otherwise clean, so only the self-intersection test fails it:
status=0; surfcheck pushed.ply --no-self-intersections -q 2>/dev/null || status=$?
[ "$status" -eq 0 ] || fail "pushed sphere without the self-intersection test exited $status"

# Text report on stdout, also when not clean; -q silences it but not the error line.
status=0; surfcheck hole.ply >hole.txt 2>hole.err || status=$?
[ "$status" -eq 3 ] || fail "hole text: exit $status"
grep -q "watertight: *no" hole.txt || fail "text report does not say watertight: no"
grep -q "boundary edge" hole.txt || fail "text report does not list the boundary edges"
status=0; surfcheck hole.ply -q >quiet.txt 2>quiet.err || status=$?
[ "$status" -eq 3 ] && [ ! -s quiet.txt ] && [ "$(wc -l <quiet.err)" -eq 1 ] || fail "-q: exit $status, stdout $(wc -c <quiet.txt) bytes"
# stdin
surfcheck - <sphere.ply -q || fail "stdin failed"
