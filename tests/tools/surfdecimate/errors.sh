# Bad input and options: the contract's exit code, one line "surfdecimate: error: WHAT (WHERE)",
# no output left behind (and an earlier output of the same name untouched).
. "$(dirname "$0")/../lib.sh"

ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}
"$PY" "$MEDMESH_SOURCE_DIR/scripts/ply_shapes.py" sphere sphere.ply --n 6 >/dev/null
surfdecimate sphere.ply --reduction 0.5 -o ok.ply -q || fail "a valid sphere was rejected"

# usage (1)
expect_failure 1 '^surfdecimate: error: give either --reduction or --target-faces' surfdecimate sphere.ply -o out.ply
expect_failure 1 '^surfdecimate: error: give either --reduction or --target-faces' \
  surfdecimate sphere.ply --reduction 0.5 --target-faces 100 -o out.ply
expect_failure 1 '^surfdecimate: error: --reduction must be in \[0, 1\), got 1$' surfdecimate sphere.ply --reduction 1 -o out.ply
expect_failure 1 '^surfdecimate: error: --reduction must be in \[0, 1\), got -0.2$' surfdecimate sphere.ply --reduction -0.2 -o out.ply
expect_failure 1 '^surfdecimate: error: .*target-faces' surfdecimate sphere.ply --target-faces 0 -o out.ply
expect_failure 1 '^surfdecimate: error: --max-error must be a positive length' surfdecimate sphere.ply --reduction 0.5 --max-error 0 -o out.ply
expect_failure 1 '^surfdecimate: error: .*method' surfdecimate sphere.ply --reduction 0.5 --method fast -o out.ply
expect_failure 1 '^surfdecimate: error: --feature-angle applies to --method pro only' \
  surfdecimate sphere.ply --reduction 0.5 --feature-angle 30 -o out.ply
expect_failure 1 '^surfdecimate: error: .*-o' surfdecimate sphere.ply --reduction 0.5

# bad input (2)
ply_header ascii 0 0 >empty.ply
expect_failure 2 '^surfdecimate: error: surface has no triangles \(empty\.ply\)$' surfdecimate empty.ply --reduction 0.5 -o out.ply
{ ply_header ascii 3 1; printf '0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^surfdecimate: error: .*\(nan\.ply, line 11\)$' surfdecimate nan.ply --reduction 0.5 -o out.ply
expect_failure 2 '^surfdecimate: error: .*\(missing\.ply' surfdecimate missing.ply --reduction 0.5 -o out.ply
echo "not a ply" >bad.ply
expect_failure 2 '^surfdecimate: error: .*\(bad\.ply, line 1\)$' surfdecimate bad.ply --reduction 0.5 -o out.ply

# Quads only: the reader triangulates them, and decimation goes on.
{ ply_header ascii 8 6; printf '0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n'
  printf '4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n'; } >quads.ply
surfdecimate quads.ply --target-faces 12 -o quads_out.ply --json >quads.json || fail "a quad cube was rejected"
[ "$(json quads.json 'j["triangles_in"]')" = 12 ] || fail "the quads were not triangulated: $(cat quads.json)"

# output cannot be written (4)
expect_failure 4 '^surfdecimate: error: .*no/such/folder/out\.ply' surfdecimate sphere.ply --reduction 0.5 -o no/such/folder/out.ply
# a failing run leaves an earlier output untouched
echo previous >kept.ply
expect_failure 2 '^surfdecimate: error: ' surfdecimate nan.ply --reduction 0.5 -o kept.ply
[ "$(cat kept.ply)" = previous ] || fail "kept.ply was overwritten by a failed run"
expect_failure 1 '^surfdecimate: error: ' surfdecimate sphere.ply --reduction 2 -o kept.ply
[ "$(cat kept.ply)" = previous ] || fail "kept.ply was overwritten by a failed run"
no_files_except sphere.ply ok.ply empty.ply nan.ply bad.ply quads.ply quads_out.ply quads.json kept.ply
