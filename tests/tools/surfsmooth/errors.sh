# Bad inputs and bad options: the contract's exit code, one error line naming what and where, and no
# output file left behind (nor a previous output half-overwritten).
. "$(dirname "$0")/../lib.sh"

ply_header() {  # FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n' "$1" "$2" "$3"
}
{ ply_header ascii 4 4; printf '0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n'; } >tet.ply
surfsmooth tet.ply -o ok.ply -q || fail "a valid tetrahedron was rejected"

# Bad inputs: exit 2.
ply_header ascii 0 0 >empty.ply
expect_failure 2 '^surfsmooth: error: surface has no triangles \(empty\.ply\)$' surfsmooth empty.ply -o out.ply
{ ply_header ascii 3 0; printf '0 0 0\n1 0 0\n0 1 0\n'; } >points_only.ply
expect_failure 2 '^surfsmooth: error: surface has no triangles \(points_only\.ply\)$' surfsmooth points_only.ply -o out.ply
{ ply_header ascii 3 1; printf '0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n'; } >nan.ply
expect_failure 2 '^surfsmooth: error: .*\(nan\.ply, line 11\)$' surfsmooth nan.ply -o out.ply
{ ply_header ascii 3 1; printf '0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n'; } >range.ply
expect_failure 2 '^surfsmooth: error: .*5.*\(range\.ply, line 13\)$' surfsmooth range.ply -o out.ply
expect_failure 2 '^surfsmooth: error: .*\(missing\.ply' surfsmooth missing.ply -o out.ply
echo "not a ply" >bad.ply
expect_failure 2 '^surfsmooth: error: .*\(bad\.ply, line 1\)$' surfsmooth bad.ply -o out.ply
expect_failure 2 '^surfsmooth: error: surface has no triangles \(stdin\)$' sh -c 'surfsmooth - -o out.ply <empty.ply'

# Bad options and values: exit 1.
expect_failure 1 '^surfsmooth: error: .*-o' surfsmooth tet.ply
expect_failure 1 '^surfsmooth: error: .*--frobnicate' surfsmooth tet.ply -o out.ply --frobnicate
expect_failure 1 '^surfsmooth: error: .*--method.*' surfsmooth tet.ply -o out.ply --method gauss
expect_failure 1 '^surfsmooth: error: .*--iterations.*at least 1' surfsmooth tet.ply -o out.ply --iterations 0
expect_failure 1 '^surfsmooth: error: .*--iterations' surfsmooth tet.ply -o out.ply --iterations ten
expect_failure 1 '^surfsmooth: error: .*--lambda.*\[0, 1\]' surfsmooth tet.ply -o out.ply --lambda 1.5
expect_failure 1 '^surfsmooth: error: .*--feature-angle' surfsmooth tet.ply -o out.ply --feature-angle 200
expect_failure 1 '^surfsmooth: error: .*--max-displacement' surfsmooth tet.ply -o out.ply --max-displacement -1
expect_failure 1 '^surfsmooth: error: .*--beta' surfsmooth tet.ply -o out.ply --method hc --beta 2
expect_failure 1 '^surfsmooth: error: --pass-band must be in \(0, 2\) for sinc, got 2\.5$' \
  surfsmooth tet.ply -o out.ply --method sinc --pass-band 2.5
expect_failure 1 '^surfsmooth: error: --pass-band must be in \(0, 1/lambda\)' \
  surfsmooth tet.ply -o out.ply --method taubin --lambda 0.5 --pass-band 2
# Option values are checked before the input is read: a usage error comes first.
expect_failure 1 '^surfsmooth: error: --pass-band must be in \(0, 2\) for sinc' \
  surfsmooth missing.ply -o out.ply --method sinc --pass-band 3
expect_failure 1 '^surfsmooth: error: --mu must be below -lambda' surfsmooth tet.ply -o out.ply --method taubin --mu -0.2
expect_failure 1 '^surfsmooth: error: give --mu or --pass-band, not both$' \
  surfsmooth tet.ply -o out.ply --method taubin --mu -0.6 --pass-band 0.1
expect_failure 1 '^surfsmooth: error: --alpha applies to --method hc only$' surfsmooth tet.ply -o out.ply --alpha 0.2
expect_failure 1 '^surfsmooth: error: --lambda applies to --method laplace and taubin only$' \
  surfsmooth tet.ply -o out.ply --method sinc --lambda 0.1
expect_failure 1 '^surfsmooth: error: --window applies to --method sinc only$' surfsmooth tet.ply -o out.ply --window nuttall
expect_failure 1 '^surfsmooth: error: .*--window' surfsmooth tet.ply -o out.ply --method sinc --window kaiser
expect_failure 1 '^surfsmooth: error: --convergence applies to --method laplace only$' \
  surfsmooth tet.ply -o out.ply --method hc --convergence 0.01
expect_failure 1 '^surfsmooth: error: .*stdout' surfsmooth tet.ply -o - --json
expect_failure 1 '^surfsmooth: error: .*\.stl' surfsmooth tet.ply -o out.stl

# Unwritable output: exit 4.
expect_failure 4 '^surfsmooth: error: .*nowhere/out\.ply' surfsmooth tet.ply -o nowhere/out.ply

# A failing run leaves an existing output of the same name as it was.
cp tet.ply previous.ply
expect_failure 1 '^surfsmooth: error: ' surfsmooth tet.ply -o previous.ply --iterations 0
expect_failure 2 '^surfsmooth: error: ' surfsmooth nan.ply -o previous.ply
cmp -s tet.ply previous.ply || fail "a failed run changed an existing output"

no_files_except tet.ply ok.ply empty.ply points_only.ply nan.ply range.ply bad.ply previous.ply
