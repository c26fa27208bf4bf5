# --method vdb (OpenVDB's level set and mesher): a closed, manifold, outward sphere near the
# marching-cubes one; --adaptivity merges flat parts into fewer triangles and stays closed; the same
# bytes for any --threads. Both methods face outward on a left-handed grid.
. "$(dirname "$0")/../lib.sh"
VOLUMES="$(dirname "$0")/volumes.py"
volume=$("$PY" "$VOLUMES" sphere sphere.mha)
dcm2vol sphere.mha --labels -o sphere.vdb -q
body() { grep -av '^comment ' "$1"; }
vol2surf sphere.vdb --method vdb -o uniform.ply --json >uniform.json
[ "$(json uniform.json "(j['method'], j['closed'], j['shells'], j['genus'], j['non_manifold_edges'])")" = "('vdb', True, 1, 0, 0)" ] ||
  fail "vdb sphere: $(cat uniform.json)"
near "$(json uniform.json "j['enclosed_volume'] / $volume")" 1 0.03 || fail "vdb volume $(json uniform.json "j['enclosed_volume']"), analytic $volume"
vol2surf sphere.vdb --method vdb --adaptivity 0.8 -o adaptive.ply --json >adaptive.json
[ "$(json adaptive.json "j['closed'] and j['genus'] == 0 and j['enclosed_volume'] > 0")" = True ] || fail "adaptive: $(cat adaptive.json)"
[ "$(json adaptive.json "j['triangles'] < 0.8 * $(json uniform.json "j['triangles']")")" = True ] ||
  fail "--adaptivity 0.8 kept $(json adaptive.json "j['triangles']") of $(json uniform.json "j['triangles']") triangles"
echo "vdb sphere: $(json uniform.json "j['triangles']") triangles uniform, $(json adaptive.json "j['triangles']") at adaptivity 0.8;" \
     "volumes $(json uniform.json "round(j['enclosed_volume'])"), $(json adaptive.json "round(j['enclosed_volume'])") mm^3 (analytic ${volume%.*})"
vol2surf sphere.vdb --method vdb --adaptivity 0.8 -o a1.ply --threads 1 -q
vol2surf sphere.vdb --method vdb --adaptivity 0.8 -o a2.ply --threads 2 -q
cmp -s <(body a1.ply) <(body a2.ply) || fail "--method vdb depends on --threads"

# A left-handed grid (k runs down): still outward, with 1.5 times the unit grid's volume.
"$PY" "$VOLUMES" flipped flipped.nrrd
dcm2vol flipped.nrrd --labels -o flipped.vdb -q
vol2surf sphere.vdb -o right.ply --json >right.json
for method in mc vdb; do
  vol2surf flipped.vdb --method $method -o flipped_$method.ply --json >flipped_$method.json
  reference=right.json; [ $method = vdb ] && reference=uniform.json
  near "$(json flipped_$method.json "j['enclosed_volume'] / (1.5 * $(json $reference "j['enclosed_volume']"))")" 1 1e-3 ||
    fail "$method on a left-handed grid: volume $(json flipped_$method.json "j['enclosed_volume']")"
done
