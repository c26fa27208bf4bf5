# Bad input: the contract's exit code, one error line naming the file, and no file written.
. "$(dirname "$0")/../lib.sh"
ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}
ply_header ascii 0 0 >empty.ply
expect_failure 2 '^surfcheck: error: surface has no triangles \(empty\.ply\)$' surfcheck empty.ply
{ ply_header ascii 3 1; printf '0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^surfcheck: error: .*\(nan\.ply, line 11\)$' surfcheck nan.ply
expect_failure 2 '^surfcheck: error: .*\(missing\.ply' surfcheck missing.ply
echo "not a ply" >bad.ply
expect_failure 2 '^surfcheck: error: .*\(bad\.ply, line 1\)$' surfcheck bad.ply
expect_failure 1 '^surfcheck: error: .*--frobnicate' surfcheck empty.ply --frobnicate
expect_failure 1 '^surfcheck: error: .*needle-angle' surfcheck empty.ply --needle-angle -1
no_files_except empty.ply nan.ply bad.ply
