# A surface against itself is exactly 0, every statistic (samples on its faces are rounding noise away
# from its triangles, below the reported resolution).
. "$(dirname "$0")/../lib.sh"
SHAPES_PLY="$MEDMESH_SOURCE_DIR/tests/tools/hausdorff/ply_shapes.py"
"$PY" "$SHAPES_PLY" sphere bumpy.ply 25 4 3
"$PY" "$SHAPES_PLY" binary bumpy.ply bumpy_float.ply
for surface in bumpy.ply bumpy_float.ply; do
  hausdorff "$surface" "$surface" --json >d.json
  [ "$(json d.json "[j[d][s] for d in ('a_to_b', 'b_to_a', 'symmetric') for s in ('max', 'mean', 'rms')]")" = "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]" ] \
    || fail "$surface against itself: $(cat d.json)"
done
