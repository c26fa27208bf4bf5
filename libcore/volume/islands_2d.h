#pragma once
//! \file Removing small 2-D islands slice by slice, as VTK's vtkImageIslandRemoval2D (the thesis'
//! optional step 2): in every slice k, each connected region of voxels equal to `island_value` that
//! has fewer than `area` pixels gets `replace_value`; larger regions and every other voxel are kept.
//! Regions connect across edges (4-connectivity, VTK's SquareNeighborhood off) or also across corners
//! (8-connectivity, SquareNeighborhood on), within the slice's whole extent.

#include <cstddef>

#include "libcore/volume/volume.h"

namespace core {

struct IslandRemoval {
  int area = 4;                  //!< regions of fewer pixels are replaced (VTK's AreaThreshold)
  double island_value = 255;     //!< VTK's IslandValue
  double replace_value = 0;      //!< VTK's ReplaceValue
  bool is_square = false;        //!< 8-connectivity (VTK's SquareNeighborhood)
  int threads = 1;               //!< slices are independent: the result does not depend on it
};

struct IslandRemovalResult {
  std::size_t islands = 0;  //!< regions replaced
  std::size_t voxels = 0;   //!< voxels replaced
};

//! \brief Replaces, in place, the small islands of `volume` (image or labels).
//! \note As in VTK, the values are compared in the voxel type: on a labels volume `island_value` and
//!   `replace_value` must be whole numbers.
//! \throw UsageError for a labels volume with a value that is not a whole number
IslandRemovalResult remove_islands_2d(Volume& volume, const IslandRemoval& params);

}  // namespace core
