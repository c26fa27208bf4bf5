#pragma once
//! \file 3-D connected components of the stored voxels (every voxel that is not background 0, whatever
//! its value), to keep the largest or drop the small ones. The voxels removed become background.

#include <cstddef>

#include "libcore/volume/neighbourhood.h"
#include "libcore/volume/volume.h"

namespace core {

struct ComponentResult {
  std::size_t components = 0;          //!< components found
  std::size_t removed_components = 0;  //!< of which removed
  std::size_t removed_voxels = 0;
  std::size_t largest = 0;             //!< voxels of the largest component
};

//! \brief Keeps only the largest component (of two as large, the one whose first voxel in i-fastest
//!   order comes first). An empty volume stays empty.
ComponentResult keep_largest_component(Volume& volume, Connectivity3D connectivity);

//! \brief Removes every component of fewer than `min_voxels` voxels.
ComponentResult remove_small_components(Volume& volume, std::size_t min_voxels, Connectivity3D connectivity);

//! \brief Counts the components without changing anything (result.removed_* are 0).
ComponentResult count_components(const Volume& volume, Connectivity3D connectivity);

}  // namespace core
