#!/usr/bin/env bash
# scripts/multi_hausdorff_bound.py on a 2x2x1 slab of unit voxels: label 1 at (0,0), 2 at (1,1),
# 3 on the other diagonal. Each voxel's own marching-cubes surface is an octahedron, so along the
# face diagonal (s, s, 0) label 1's surface is (2s - 0.5)/sqrt 2 away, label 2's (1.5 - 2s)/sqrt 2
# and label 3's 0.5/sqrt 2 everywhere: no conforming surface keeps all three within 1/(2 sqrt 2)
# = 0.3536 mm of their own. With limits 0.3, 0.3, 0.4 label 3 can take the middle (feasible);
# with 0.3 for all, the least excess is 0.0536 mm, and label 1 needs 0.4071 mm (where label 2's
# distance falls to 0.3) if the others keep theirs.
source "$(dirname "$0")/../lib.sh"
require_python_module vtk
"$PY" - <<'PY'
import numpy as np
open("slab.mhd", "w").write("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
                            "TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 0 0 0\nElementSpacing = 1 1 1\n"
                            "DimSize = 2 2 1\nElementType = MET_UCHAR\nElementDataFile = slab.raw\n")
np.array([[[1, 3], [3, 2]]], dtype=np.uint8).tofile("slab.raw")  # z, y, x
PY
bound="$PY $MEDMESH_SOURCE_DIR/scripts/multi_hausdorff_bound.py slab.mhd --bin $MEDMESH_BIN --samples 2001 --json"
$bound --limits 1=0.3,2=0.3,3=0.4 >loose.json
$bound --limits 1=0.3,2=0.3,3=0.3 --names 1=one,2=two,3=three --md tight.md >tight.json
[ "$(json loose.json 'j["contested_faces"]')" = 1 ] || fail "one contested face expected: $(cat loose.json)"
near "$(json loose.json 'j["faces"][0]["geometric_bound"]')" 0.35355 0.001 || fail "geometric bound: $(cat loose.json)"
near "$(json loose.json 'j["faces"][0]["contact_bound"]')" 0.35355 0.001 || fail "contact bound"
[ "$(json loose.json 'j["faces_where_the_limits_cannot_all_be_met"]')" = 0 ] || fail "label 3 can take the middle"
near "$(json loose.json 'j["faces"][0]["excess_over_limits"]')" -0.04645 0.001 || fail "loose excess"
[ "$(json tight.json 'j["faces_where_the_limits_cannot_all_be_met"]')" = 1 ] || fail "tight limits cannot be met"
near "$(json tight.json 'j["largest_excess"]')" 0.05355 0.001 || fail "tight excess: $(cat tight.json)"
near "$(json tight.json 'j["tissues"][0]["bound_if_others_keep_their_limits"]')" 0.40711 0.001 || fail "label 1's bound"
near "$(json tight.json 'j["tissues"][1]["bound_if_others_keep_their_limits"]')" 0.40711 0.001 || fail "label 2's bound"
grep -q '^| one | 1 | 1 | 0.300 | 0.407 | 0.354 |$' tight.md || fail "table: $(cat tight.md)"
# A background corner lets the two labels keep apart, as their own surfaces do: nothing contested.
"$PY" -c 'import numpy as np; np.array([[[1, 0], [3, 2]]], dtype=np.uint8).tofile("slab.raw")'
$bound >open.json
[ "$(json open.json 'j["contested_faces"]')" = 0 ] || fail "a background corner is no contest"
