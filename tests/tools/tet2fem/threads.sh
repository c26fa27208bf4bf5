#!/usr/bin/env bash
# Threads make a deck's pieces (nodes and elements 8192 at a time, each set) side by side and the
# face passes and regions of its model (which every format writes): the .inp and .bdf (pieces) and
# the .msh (the model only) are the same, byte for byte, for 1, 2 and 3 threads, on a mesh of
# several pieces each (17 thousand nodes, 87 thousand tets, two regions), and the reports agree but
# for their timing.
source "$MEDMESH_SOURCE_DIR/tests/tools/lib.sh"
tetgen_mesh two-spheres "-pq1.414a0.2AQ" >/dev/null
[ "$(head -1 two-spheres.1.node | cut -d' ' -f1)" -gt 16384 ] || fail "the mesh is too small for several pieces"
printf 'label,name,E,nu,density\n1,soft,10,0.45,1.0e-9\n2,hard,17000,0.3,1.9e-9\n' >materials.csv
strip() { grep -v 'medmesh [0-9.]*: tet2fem' "$1"; }  # the command line, with its --threads
for ext in inp bdf msh; do
  for threads in 1 2 3; do
    tet2fem two-spheres.1 -o t$threads.$ext --materials materials.csv --threads $threads --json >t$threads.$ext.json ||
      fail "tet2fem -o t$threads.$ext --threads $threads failed"
  done
  for threads in 2 3; do
    cmp -s <(strip t1.$ext) <(strip t$threads.$ext) || fail ".$ext: --threads $threads writes other bytes than --threads 1"
    "$PY" - t1.$ext.json t$threads.$ext.json <<'PY' || fail ".$ext: the reports of 1 and $threads threads differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for j in (a, b):
    for key in ("timing", "seconds", "peak_memory_bytes", "outputs"):
        j.pop(key, None)
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
  done
done
