#pragma once
//! \file Internal to vol2tet's mesher: the result's mesh and boundary from the best try.

#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/selection.h"
#include "libcore/tetmesh/label_stages/tries.h"

namespace core::label_stages {

//! Sets `result.mesh` (tets with their label, faces into the mesh as TetGen's) and
//! `result.boundary` (each triangle once, outward from the larger label of its two sides). The
//! world mesh's points and tets are moved into the result (best.world is left without them).
void assemble(BestTry& best, const Selection& s, LabelMeshResult& result);

}  // namespace core::label_stages
