# Every failure: the contract's exit code, one line "tetquality: error: WHAT (WHERE)", no output left.
. "$(dirname "$0")/../lib.sh"

# usage (1)
expect_failure 1 '^tetquality: error: .*--no-such-option' tetquality --no-such-option x.1
expect_failure 1 '^tetquality: error: ' tetquality
expect_failure 1 '^tetquality: error: .*threads' tetquality --threads -2 x.1
expect_failure 1 '^tetquality: error: --per-element takes a single input' tetquality a.1 b.1 --per-element q.vtk

# bad input (2)
expect_failure 2 '^tetquality: error: .*\(missing\.1' tetquality missing.1
expect_failure 2 '^tetquality: error: .*\(missing\.vtk' tetquality missing.vtk

printf '4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n' >good.1.node
printf '1 4 0\n1 1 2 3 4\n' >good.1.ele
tetquality good.1 >/dev/null || fail "a valid mesh was rejected"

printf '1 4 0\n1 1 2 3 9\n' >bad.1.ele; cp good.1.node bad.1.node
expect_failure 2 '^tetquality: error: .*9.*\(bad\.1\.ele, line 2\)' tetquality bad.1

printf '4 3 0 0\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n4 0 0 1\n' >nan.1.node; cp good.1.ele nan.1.ele
expect_failure 2 '^tetquality: error: .*\(nan\.1\.node, line 3\)' tetquality nan.1
printf '4 3 0 0\n1 0 0 0\n2 1 0 0\n3 inf 1 0\n4 0 0 1\n' >inf.1.node; cp good.1.ele inf.1.ele
expect_failure 2 '^tetquality: error: .*\(inf\.1\.node, line 4\)' tetquality inf.1

printf '0 4 0\n' >empty.1.ele; cp good.1.node empty.1.node
expect_failure 2 '^tetquality: error: mesh has no tetrahedra \(empty\.1' tetquality empty.1

# a truncated binary VTK file
tetquality good.1 --per-element whole.vtk
head -c 300 whole.vtk >truncated.vtk
expect_failure 2 '^tetquality: error: .*\(truncated\.vtk, (byte|line) [0-9]+\)' tetquality truncated.vtk
rm whole.vtk truncated.vtk

# output cannot be written (4): nothing is left behind
expect_failure 4 '^tetquality: error: .*no/such/folder/q\.vtk' tetquality good.1 --per-element no/such/folder/q.vtk
# a failing input leaves no --per-element output, and an earlier file of that name untouched
echo previous >q.vtk
expect_failure 2 '^tetquality: error: ' tetquality bad.1 --per-element q.vtk
[ "$(cat q.vtk)" = previous ] || fail "q.vtk was overwritten by a failed run"
rm q.vtk
no_files_except good.1.node good.1.ele bad.1.node bad.1.ele nan.1.node nan.1.ele inf.1.node inf.1.ele \
  empty.1.node empty.1.ele
