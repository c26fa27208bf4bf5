# --max-error bounds the distance between input and output: the hausdorff report (--measure) stays
# within it for both methods, while the unbounded run of the same reduction goes beyond it.
. "$(dirname "$0")/../lib.sh"
"$PY" "$MEDMESH_SOURCE_DIR/scripts/ply_shapes.py" bumpy-sphere bumpy.ply --n 10 --size 20 >/dev/null
for method in quadric pro; do
  surfdecimate bumpy.ply --reduction 0.95 --method "$method" --measure -o free.ply --json >free.json
  surfdecimate bumpy.ply --reduction 0.95 --method "$method" --max-error 0.2 --measure -o bounded.ply --json >bounded.json
  free=$(json free.json 'j["hausdorff"]["symmetric"]["max"]')
  bounded=$(json bounded.json 'j["hausdorff"]["symmetric"]["max"]')
  echo "$method: unbounded $(json free.json 'j["triangles_out"]') triangles, Hausdorff $free; --max-error 0.2: $(json bounded.json 'j["triangles_out"]') triangles, Hausdorff $bounded"
  [ "$(json bounded.json 'j["hausdorff"]["symmetric"]["max"] <= 0.2')" = True ] || fail "$method broke --max-error: $bounded"
  [ "$(json free.json 'j["hausdorff"]["symmetric"]["max"] > 0.2')" = True ] || fail "$method: the case does not exercise the bound"
  [ "$(json bounded.json 'j["parameters"]["max_error"]')" = 0.2 ] || fail "the report lacks the bound"
  [ "$(json bounded.json 'j["reduction_achieved"] > 0.3')" = True ] || fail "$method: the bound stopped everything"
done
