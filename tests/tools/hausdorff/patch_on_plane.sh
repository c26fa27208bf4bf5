# The thesis' Figure 4.3: a unit patch A lying on a 5 x 5 mm plane B. A -> B is 0; B -> A is the
# planar distance to the patch: max 2 sqrt 2 (B's corners), mean (8 + 32 (sqrt 2 + asinh 1) / 3) / 25,
# rms sqrt((32 / 3 + 128 / 3) / 25) (strips and corners around the patch, integrated by hand).
. "$(dirname "$0")/../lib.sh"
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" square patch.ply 0 0 1 4 0
"$PY" "$SHAPES_PLY" square plane.ply -2 -2 5 50 0
hausdorff patch.ply plane.ply --samples 400000 --json >d.json
for statistic in max mean rms; do
  [ "$(json d.json "j['a_to_b']['$statistic']")" = 0.0 ] || fail "A -> B $statistic is not 0: $(cat d.json)"
done
read -r max mean rms < <("$PY" -c 'import math; print(2 * 2 ** 0.5, (8 + 32 * (2 ** 0.5 + math.asinh(1)) / 3) / 25, (160 / 3 / 25) ** 0.5)')
near "$(json d.json "j['b_to_a']['max']")" "$max" 1e-9 || fail "B -> A max $(json d.json "j['b_to_a']['max']"), expected $max"
near "$(json d.json "j['b_to_a']['mean']")" "$mean" "$("$PY" -c "print(1e-3 * $mean)")" || fail "B -> A mean, expected $mean: $(cat d.json)"
near "$(json d.json "j['b_to_a']['rms']")" "$rms" "$("$PY" -c "print(1e-3 * $rms)")" || fail "B -> A rms, expected $rms: $(cat d.json)"
[ "$(json d.json "j['symmetric'] == j['b_to_a']")" = True ] || fail "symmetric should be B -> A here"
