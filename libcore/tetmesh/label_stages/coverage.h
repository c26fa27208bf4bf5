#pragma once
//! \file Internal to vol2tet's mesher: what the tets cover of each component, and the per-label and
//! per-component accounting of the result.

#include <cstddef>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/component_distance.h"
#include "libcore/tetmesh/label_stages/components.h"
#include "libcore/tetmesh/label_stages/selection.h"
#include "libcore/tetmesh/label_stages/thickness.h"
#include "libcore/volume/volume.h"

namespace core::label_stages {

//! Per component, its voxels whose centre lies in a tet of its label (local coordinates of `b`).
std::vector<std::size_t> covered_voxels(const detail::CgalMesh& m, const detail::LabelBlock& b, const Components& c);

//! Sets `result.labels` and `result.components` from the selection, components, thin parts, the
//! coverage, each component's distance and `result.mesh` (whose tets are in subdomains `tet_subdomain`).
void summarise(const Selection& s, const Components& c, const std::vector<bool>& is_dropped, const ThinParts& thin,
               const std::vector<std::size_t>& covered, const std::vector<ComponentDistance>& distances,
               const std::vector<int>& tet_subdomain, const GridGeometry& g, LabelMeshResult& result);

}  // namespace core::label_stages
