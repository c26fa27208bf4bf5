# The phantom's organs separate by thresholding: each organ's intensity window (volseg
# --threshold) selects that organ's true voxels (volphantom --truth) but for a few noise voxels,
# and connected components do the rest: the spleen window also picks the lesion inside the liver,
# which --keep-largest removes; the kidneys are two components.
. "$(dirname "$0")/../lib.sh"
volphantom -o dicom --truth truth.vdb >/dev/null
dcm2vol dicom -o image.vdb
volinfo truth.vdb --json >truth.json
# label window expected-voxels-after-keep-largest-or-empty
check() {
  local label=$1 window=$2
  volseg image.vdb --threshold "$window" -o "organ$label.vdb" --json >"organ$label.json"
  local got truth
  got=$(json "organ$label.json" 'j["stored_voxels"]')
  truth=$(json truth.json "j['labels']['$label']")
  # Noise is 30, windows reach 4 standard deviations: at most 0.1% of voxels may be misplaced.
  near "$got" "$truth" "$("$PY" -c "print(max(3, $truth * 0.001))")" || fail "label $label: window $window selects $got voxels, truth has $truth"
}
check 1 150:450
check 2 450:750
check 3 750:1050
check 4 1050:1350
volseg image.vdb --threshold 750:1050 --keep-largest -o spleen.vdb --json >spleen.json
[ "$(json spleen.json 'j["steps"][1]["components"]')" -ge 2 ] || fail "the spleen window should hold the spleen and the lesion"
removed=$(json spleen.json 'j["steps"][1]["removed_voxels"]')
"$PY" -c "import sys; sys.exit(0 if 40 <= $removed <= 200 else 1)" || fail "keep-largest removed $removed voxels, expected the lesion (about 80)"
volseg image.vdb --threshold 1050:1350 --min-component 100 -o kidneys.vdb --json >kidneys.json
[ "$(json kidneys.json 'j["steps"][1]["components"]')" -eq 2 ] || fail "expected two kidneys, got $(json kidneys.json 'j["steps"][1]["components"]') components"
