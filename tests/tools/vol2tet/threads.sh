# The same bytes for every thread count, and twice the same with one thread: two nested labels (an
# interface, a boundary, both sliding surfaces) meshed with --threads 1 (twice), 2 and 3; the files'
# first line names the command and is left out. Then an asymmetric range (--min-dihedral 15
# --max-dihedral 150), where caps above 165 degrees have a quality below zero: no tet may be
# inverted or flat.
. "$(dirname "$0")/../lib.sh"
"$PY" "$(dirname "$0")/volumes.py" nested nested.mha >/dev/null
dcm2vol nested.mha --labels -o nested.vdb -q
for run in 1 1b 2 3; do
  vol2tet nested.vdb --all-labels -o t$run --no-vtk --threads ${run%b} --json >t$run.json
done
for run in 1b 2 3; do
  for ext in node ele face; do
    cmp -s <(tail -n +2 t1.$ext) <(tail -n +2 t$run.$ext) ||
      fail "--threads ${run%b} (run $run) gives another .$ext than --threads 1"
  done
done
vol2tet nested.vdb --all-labels -o asym --no-vtk --min-dihedral 15 --max-dihedral 150 --json >asym.json
[ "$(json asym.json "(j['inverted'], j['degenerate'])")" = "(0, 0)" ] ||
  fail "asymmetric range: inverted, degenerate $(json asym.json "(j['inverted'], j['degenerate'])")"
echo "nested labels: $(json t1.json "j['tets']") tets, the same bytes for 1, 2 and 3 threads;" \
  "asymmetric range: $(json asym.json "j['tets']") tets, none inverted"
