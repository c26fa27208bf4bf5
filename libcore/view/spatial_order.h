#pragma once
//! \file A tet mesh renumbered for compact pages: tets along a space-filling curve, points by first
//! use. Neighbouring tets then share recently numbered points, so the page's index arrays become
//! small numbers (view_scene's varint encodings) instead of 32-bit indices in random order.

#include <cstdint>
#include <vector>

#include "libcore/tetmesh/tet_mesh.h"

namespace core {

struct SpatialOrder {
  TetMesh mesh;                          //!< points, tets and their attributes renumbered
  std::vector<std::uint32_t> old_point;  //!< the input's index of each point of `mesh`
  std::vector<std::uint32_t> old_tet;    //!< the input's index of each tet of `mesh`
};

//! \brief Tets sorted by the Morton code of their centroids (21 bits an axis over the mesh's bounding
//! box; ties keep the input order), points numbered in order of first use by those tets, unused
//! points last in input order. Points, tets, tet attributes and point fields move together; other
//! members (markers, faces, midside nodes) are not carried. \pre every tet names existing points
SpatialOrder spatially_ordered(const TetMesh& mesh);

}  // namespace core
