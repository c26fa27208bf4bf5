# Zero-volume and inverted tets are what tetquality measures, not bad input: a tet that repeats a
# node and one with four coplanar nodes are counted as `degenerate`, a tet with its node order
# reversed as `inverted`, each by hand-built two-tet meshes; exit 0. meshconvert passes them on
# unchanged. (tet2fem refuses zero-volume tets: tests/badinput.)
. "$(dirname "$0")/../lib.sh"
nodes() { printf '5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 %s\n' "$1" >"$2.node"; }
elements() { printf '2 4 0\n1 1 2 3 4\n2 %s\n' "$1" >"$2.ele"; }
nodes "1 1 1" repeated; elements "2 3 3 5" repeated
nodes "1 1 -1" flat; elements "2 3 4 5" flat          # node 5 on the plane x + y + z = 1 of nodes 2, 3, 4
nodes "1 1 1" inverted; elements "2 4 3 5" inverted  # the good orientation is 2 3 4 5
for mesh in repeated flat inverted; do
  tetquality $mesh --json >$mesh.json || fail "tetquality refused the $mesh mesh"
done
expect() { [ "$(json "$1.json" "(j['tets'], j['degenerate'], j['inverted'])")" = "$2" ] || fail "$1: (tets, degenerate, inverted) = $(json "$1.json" "(j['tets'], j['degenerate'], j['inverted'])"), expected $2"; }
expect repeated "(2, 1, 0)"
expect flat "(2, 1, 0)"
expect inverted "(2, 0, 1)"
near "$(json flat.json "j['volume']['min']")" 0 0 || fail "the flat tet's volume is not 0"
near "$(json flat.json "j['volume']['total']")" 0.1666666666666667 1e-12 || fail "total volume of the flat mesh"

meshconvert repeated -o repeated.vtk -q || fail "meshconvert refused a repeated-node tet"
tetquality repeated.vtk --json >converted.json
[ "$(json converted.json "(j['tets'], j['degenerate'])")" = "(2, 1)" ] || fail "meshconvert changed the tets: $(cat converted.json)"
