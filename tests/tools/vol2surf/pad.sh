# A 0/255 mask (volseg's form) touching the volume's border: iso 127.5 by default; without --pad the
# surface is open there, with a warning naming the open edges and --pad; with --pad it is closed and
# encloses the box the mask fills (faces half way between inside and outside voxels, corners cut).
. "$(dirname "$0")/../lib.sh"
"$PY" "$(dirname "$0")/volumes.py" mask mask.mha
dcm2vol mask.mha --image -o mask.vdb -q
vol2surf mask.vdb -o open.ply --json >open.json 2>open.err
[ "$(json open.json "j['iso']")" = 127.5 ] || fail "default iso for a mask: $(json open.json "j['iso']")"
[ "$(json open.json "j['closed']")" = False ] || fail "the surface meeting the border is reported closed"
[ "$(json open.json "j['boundary_edges'] > 0 and j['non_manifold_edges'] == 0")" = True ] || fail "open surface: $(cat open.json)"
grep -Eq '^vol2surf: warning: the surface is open: [0-9]+ boundary edges .*--pad' open.err || fail "no warning: $(cat open.err)"
vol2surf mask.vdb -o closed.ply --pad --json >closed.json 2>closed.err
[ "$(json closed.json "(j['closed'], j['shells'], j['genus'], j['pad'])")" = "(True, 1, 0, True)" ] || fail "padded: $(cat closed.json)"
[ -s closed.err ] && fail "warnings for a closed surface: $(cat closed.err)"
# The block is voxels i 0..4, j 2..7, k 2..6: 5.5 x 6 x 5 mm between half-way faces (the padding is
# outside i = 0), less what marching cubes cuts off its edges and corners.
"$PY" -c "
import json, sys
v = json.load(open('closed.json'))['enclosed_volume']
box = 5.5 * 6 * 5
sys.exit(0 if 0.85 * box < v < box else 'volume %g, box %g' % (v, box))
" || fail "padded volume"
# -q silences the warning
vol2surf mask.vdb -o quiet.ply -q 2>quiet.err
[ -s quiet.err ] && fail "-q printed: $(cat quiet.err)"
true
