#pragma once
//! \file Internal to vol2tet's mesher: a CGAL mesh renumbered in space.

#include "libcore/tetmesh/label_mesh_cgal.h"

namespace core::label_stages {

//! Renumbers the points along a Morton curve of the block and the tets by their first point, so
//! that neighbours in the mesh are neighbours in memory. CGAL numbers them in insertion order,
//! scattered over the whole block: on the whole frog (2.7M tets) the sliver removal's local
//! changes then spent most of their time waiting for memory, 10 times longer per tet than on one
//! tissue. Deterministic: ties keep the old order.
void order_spatially(detail::CgalMesh& m, const detail::LabelBlock& b);

}  // namespace core::label_stages
