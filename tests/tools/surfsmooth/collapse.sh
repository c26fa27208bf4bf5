# A closed shell of a few vertices (the octahedron marching cubes makes of a single voxel) has no
# low frequencies: the sinc filter (as VTK's) takes it to a point. The report counts it and one
# warning says so; the thesis' Laplacian leaves it a shell, and says nothing.
. "$(dirname "$0")/../lib.sh"
printf 'ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\nelement face 8\nproperty list uchar int vertex_indices\nend_header\n' >voxel.ply
printf '10.5 0 0\n9.5 0 0\n10 0.5 0\n10 -0.5 0\n10 0 0.5\n10 0 -0.5\n' >>voxel.ply
printf '3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n' >>voxel.ply
surfsmooth voxel.ply -o sinc.ply --method sinc --json >sinc.json 2>sinc.err || fail "sinc failed: $(cat sinc.err)"
[ "$(json sinc.json 'j["volume"]["collapsed_shells"]')" = 1 ] || fail "collapse not counted: $(cat sinc.json)"
[ "$(json sinc.json 'abs(j["volume"]["after"]) < 1e-3 * j["volume"]["before"]')" = True ] || fail "the shell did not collapse"
[ "$(wc -l <sinc.err)" -eq 1 ] && grep -Eq '^surfsmooth: warning: 1 closed shell collapsed or turned inside out' sinc.err \
  || fail "warning: $(cat sinc.err)"
surfsmooth voxel.ply -o laplace.ply --json >laplace.json 2>laplace.err || fail "laplace failed"
[ "$(json laplace.json 'j["volume"]["collapsed_shells"]')" = 0 ] || fail "laplace: $(cat laplace.json)"
[ ! -s laplace.err ] || fail "laplace warned: $(cat laplace.err)"
