#pragma once
//! \file Dense access to boxes of a sparse Volume, for algorithms that sweep it block by block
//! (marching cubes): the bounds of the voxels a predicate selects, and a box classified by it.
//!
//! A voxel's value is what the grid stores for it, as Volume::value() gives it: 0 where nothing is
//! stored. Everything here reads the grid only, so it may run on several threads at once. Boxes are
//! dense_block.h's IndexBox; unlike its blocks (a copy of the values, through OpenVDB's copyToDense),
//! read_box classifies the voxels as it reads them, leaf by leaf, and copies values only when asked.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "libcore/volume/dense_block.h"
#include "libcore/volume/volume.h"

namespace core {

//! The voxels a surface encloses: value == label when a label is given, else value >= iso.
struct VoxelSelection {
  double iso = 0.5;
  std::optional<std::int32_t> label;

  bool contains(double value) const { return label ? value == static_cast<double>(*label) : value >= iso; }
};

//! \brief The smallest box holding every voxel of the extent [0, size) that `selection` contains.
//!   When the background value 0 is selected, that is the whole extent (as soon as one voxel is
//!   not stored). Empty when nothing is selected. Leaf nodes are scanned on `threads` threads.
IndexBox selected_bounds(const Volume& volume, const VoxelSelection& selection, int threads = 1);

//! \brief Classifies the voxels of `box` (i fastest, then j, then k): inside[p] = 1 when `selection`
//!   contains the voxel's value, else 0; and when `values` is not null, values[p] = the value (as float).
//!   Voxels of the box outside the volume's extent read as 0. Reads the grid leaf by leaf (and tile by
//!   tile) without a dense copy of the values.
void read_box(const Volume& volume, const IndexBox& box, const VoxelSelection& selection, std::uint8_t* inside,
              float* values = nullptr);

}  // namespace core
