# Concentric spheres of radii 10 and 11 mm, tessellated differently: every statistic, both ways and
# symmetric, is 1 mm to 1% (the polyhedra's sagittas are below 0.1%); the text report says the same.
. "$(dirname "$0")/../lib.sh"
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" sphere inner.ply 10 5
"$PY" "$SHAPES_PLY" sphere outer.ply 11 4
hausdorff inner.ply outer.ply --json >d.json
for direction in a_to_b b_to_a symmetric; do
  for statistic in max mean rms; do
    value=$(json d.json "j['$direction']['$statistic']")
    near "$value" 1 0.01 || fail "$direction.$statistic = $value, expected 1 mm to 1%"
  done
done
[ "$(json d.json "j['samples']['a']")" = 204800 ] || fail "inner sphere: expected 10 x 20480 samples"
[ "$(json d.json "j['samples']['b']")" = 100000 ] || fail "outer sphere: expected the 100k floor"
near "$(json d.json "j['bbox_diagonal']")" "$("$PY" -c 'print(22 * 3 ** 0.5)')" 1e-6 || fail "bad bbox_diagonal"
hausdorff inner.ply outer.ply >d.txt
grep -Eq '^symmetric +max 1(\.0*)? ' d.txt || grep -Eq '^symmetric +max 0\.99' d.txt || fail "text report: $(cat d.txt)"
grep -q '^A -> B ' d.txt && grep -q '^B -> A ' d.txt || fail "text report lacks a direction: $(cat d.txt)"
