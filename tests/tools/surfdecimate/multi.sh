# surfdecimate on multi-material surfaces (vol2surf --all-labels of three touching boxes and of a
# torus around a cylinder), both methods: every label's boundary stays closed and oriented, each
# interface one sheet, every junction curve keeps its corners and its sheets (pro decimates it along
# itself: fewer edges, one removal per edge; quadric keeps every edge), no face comes to intersect
# another, the triangles are fewer, each label's volume within 1%; the per-material report.
. "$(dirname "$0")/../lib.sh"
MAKER="$MEDMESH_SOURCE_DIR/tests/tools/multi_volumes.py"
CHECK="$MEDMESH_SOURCE_DIR/tests/tools/multi_check.py"
for shape in boxes torus; do
  "$PY" "$MAKER" $shape $shape.mha >/dev/null
  dcm2vol $shape.mha --labels -o $shape.vdb -q
  vol2surf $shape.vdb --all-labels --ascii -o $shape.ply -q
  "$PY" "$CHECK" surface $shape.ply >before.json
  for method in pro quadric; do
    surfdecimate $shape.ply --method $method --reduction 0.6 --ascii -o dec.ply --json >dec.json
    "$PY" "$CHECK" surface dec.ply >after.json
    [ "$(json after.json "all(n == 0 for n in j['unmatched_edges'].values()) and j['duplicate_triangles'] == 0")" = True ] ||
      fail "$shape $method: a label's boundary is open or doubled: $(cat after.json)"
    for key in corner_points junction_curves; do
      [ "$(json before.json "j['$key']")" = "$(json after.json "j['$key']")" ] || fail "$shape $method: $key changed"
    done
    edges_before=$(json before.json "j['junction_edges']") edges_after=$(json after.json "j['junction_edges']")
    if [ $method = pro ]; then
      [ "$edges_after" -lt "$edges_before" ] || fail "$shape pro: the junction curves were not decimated ($edges_before edges)"
      [ $((edges_before - edges_after)) = "$(json dec.json "j['junction_removals']")" ] ||
        fail "$shape pro: $edges_before -> $edges_after junction edges, $(json dec.json "j['junction_removals']") removals"
    else
      [ "$edges_after" = "$edges_before" ] || fail "$shape quadric: junction edges $edges_before -> $edges_after"
    fi
    [ "$(json dec.json "j['triangles_out'] < 0.8 * j['triangles_in']")" = True ] ||
      fail "$shape $method: too little reduction $(json dec.json "j['reduction_achieved']")"
    surfcheck dec.ply --json >check.json || true
    [ "$(json check.json "j['defect_counts'].get('self_intersecting_pairs', 0) if j['self_intersections_checked'] else -1")" = 0 ] || fail "$shape $method: faces intersect"
    [ "$(json dec.json "j['intersections']['pairs_left'] == 0 and j['materials']['consistent_after']")" = True ] ||
      fail "$shape $method: report $(cat dec.json)"
    for n in $(json dec.json "' '.join(str(i) for i in range(len(j['materials']['per_material'])))"); do
      change=$(json dec.json "j['materials']['per_material'][$n]['volume_change_percent']")
      near "$change" 0 1 || fail "$shape $method: material $n changed volume by $change %"
    done
    echo "$shape $method: $(json dec.json "j['triangles_in']") -> $(json dec.json "j['triangles_out']") triangles, junction edges $edges_before -> $edges_after, volume changes $(json dec.json "[round(m['volume_change_percent'], 3) for m in j['materials']['per_material']]") %"
  done
done
