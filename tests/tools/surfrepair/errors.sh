# Bad input: the contract's exit code, one error line naming the file, and no output left.
. "$(dirname "$0")/../lib.sh"
ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}
ply_header ascii 0 0 >empty.ply
expect_failure 2 '^surfrepair: error: surface has no triangles \(empty\.ply\)$' surfrepair empty.ply -o out.ply
{ ply_header ascii 3 1; printf '0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^surfrepair: error: .*\(nan\.ply, line 11\)$' surfrepair nan.ply -o out.ply
expect_failure 2 '^surfrepair: error: .*\(missing\.ply' surfrepair missing.ply -o out.ply
{ ply_header ascii 3 1; printf '0 0 0\n1 0 0\n2 0 0\n3 0 1 1\n'; } >flat.ply
expect_failure 3 '^surfrepair: error: no faces are left .*\(flat\.ply\)$' surfrepair flat.ply -o out.ply
expect_failure 1 '^surfrepair: error: .*-o' surfrepair flat.ply
expect_failure 1 '^surfrepair: error: .*merge-distance' surfrepair flat.ply -o out.ply --merge-distance -1
"$PY" "$MEDMESH_SOURCE_DIR/scripts/defect_shapes.py" sphere sphere.ply >/dev/null
expect_failure 4 '^surfrepair: error: .*nowhere/out\.ply' surfrepair sphere.ply -o nowhere/out.ply
# A previous output of the same name stays untouched when the run fails.
echo previous >keep.ply
expect_failure 2 '^surfrepair: error: .*empty\.ply' surfrepair empty.ply -o keep.ply
[ "$(cat keep.ply)" = previous ] || fail "a failed run overwrote keep.ply"
no_files_except empty.ply nan.ply flat.ply sphere.ply keep.ply
