#pragma once
//! \file A box of voxels cut out of a dense volume (the thesis' VOI, vtkExtractVOI), with world
//! positions kept: voxel (i0, j0, k0) of the input is voxel (0, 0, 0) of the result, at the same place.

#include <array>
#include <string>

#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace core {

//! Voxel index ranges, both ends included (as VTK's VOI): first[a] <= last[a].
struct CropBox {
  std::array<int, 3> first{0, 0, 0};
  std::array<int, 3> last{-1, -1, -1};  //!< -1 = up to the last voxel of the axis
};

//! Parses "i0:i1,j0:j1,k0:k1" (inclusive ranges; an empty end means the first or last voxel, so
//! ":,:,10:20" keeps slices 10 to 20). \throw UsageError when the text is malformed
CropBox parse_crop_box(const std::string& text);

//! The voxels of `box` (an end of -1 is the last voxel of its axis); kind and metadata kept.
//! \throw UsageError when the box is empty or reaches outside the volume
DenseVolume crop(const DenseVolume& volume, const CropBox& box);
//! The same for a sparse volume, slab by slab: it costs the result and one slab.
Volume crop(const Volume& volume, const CropBox& box);

}  // namespace core
