# Our own pipeline on the frog: marching cubes (vol2surf) of the retina, kidney and spleen, quadric
# decimation to 10% (which lets thin parts pass through each other), then surfrepair: whatever it
# accepts (exit 0) surfcheck passes, and the repair stays local (Hausdorff mean, when built).
. "$(dirname "$0")/../lib.sh"
frog="${MEDMESH_SHARED:-/work/shared}/data/frog/frogtissue.mhd"
[ -f "$frog" ] || skip "$frog not found"
for tool in dcm2vol vol2surf surfdecimate surfcheck; do [ -x "$MEDMESH_BIN/$tool" ] || skip "$tool not built"; done
dcm2vol "$frog" -o frog.vdb -q || fail "dcm2vol failed"
unclean=0
for label in 4 8 14; do
  vol2surf frog.vdb --label $label -o t$label.ply -q || fail "vol2surf --label $label failed"
  surfdecimate t$label.ply --reduction 0.9 --method quadric --preserve-topology -o d$label.ply -q || fail "surfdecimate $label failed"
  status=0; surfcheck d$label.ply -q 2>/dev/null || status=$?
  [ "$status" -eq 0 ] && continue
  unclean=$((unclean + 1))
  surfrepair d$label.ply -o r$label.ply --json >r$label.json 2>r$label.err || fail "label $label: surfrepair failed: $(cat r$label.err)"
  surfcheck r$label.ply --json >c$label.json || fail "label $label: the repaired surface fails surfcheck: $(json c$label.json 'j["summary"]')"
  [ "$(json r$label.json 'j["changes"]["self_intersections"] > 0')" = True ] || fail "label $label: no intersections reported"
  if [ -x "$MEDMESH_BIN/hausdorff" ]; then
    hausdorff d$label.ply r$label.ply --json >h$label.json || fail "hausdorff failed"
    [ "$(json h$label.json 'j["symmetric"]["mean"] < 0.05')" = True ] || fail "label $label: mean distance $(json h$label.json 'j["symmetric"]["mean"]') mm"
  fi
done
echo "$unclean of 3 decimated tissues needed a repair"
[ "$unclean" -gt 0 ] || skip "the decimation left every tissue clean: nothing to repair"
