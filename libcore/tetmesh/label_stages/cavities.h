#pragma once
//! \file Internal to vol2tet's mesher: the background's parts enclosed by the labels (cavities), each
//! with its voxel farthest from the labels, where a seed's rays start.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"

namespace core::label_stages {

//! Cavities in the order find_components(b, true) numbers them (of their first voxel in block
//! order), the outside (the part holding voxel 0) left out.
struct Cavities {
  std::vector<std::size_t> deepest;  //!< the first voxel (block order) of largest distance to a label
  std::vector<std::int32_t> depth;   //!< that squared distance, voxel units
};

//! \brief The cavities of `b` from runs of background along its rows, joined row to row, and the
//!   distance to the labels over the box of the cavities only: the same as the background's
//!   components and a distance transform of the whole block, without either pass over its
//!   (mostly outside) background.
//! \pre the voxels on the block's faces are background (the selection's margin)
Cavities find_cavities(const detail::LabelBlock& b, int threads);

}  // namespace core::label_stages
