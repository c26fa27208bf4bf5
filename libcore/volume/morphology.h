#pragma once
//! \file Binary morphology on a mask (255 inside, 0 outside, as select.h makes it): dilation, erosion,
//! closing (dilate then erode: fills gaps and dents narrower than the element) and opening (erode then
//! dilate: removes parts thinner than the element).
//!
//! The structuring element is centred on the voxel, in voxel units (not millimetres, so it is not
//! round on anisotropic voxels): `ball` of radius R = the offsets (di, dj, dk) with
//! di^2 + dj^2 + dk^2 <= R^2 (R = 1: the voxel and its 6 face neighbours; R = 2: 33 voxels), exactly through
//! a Euclidean distance transform; `cube` of radius R = the (2R + 1)^3 voxels with max |d| <= R.
//! Around the volume's extent lies background: a closing may grow past the border before it shrinks
//! back (so it never removes a voxel), and an erosion eats objects from the border.

#include <cstddef>

#include "libcore/volume/volume.h"

namespace core {

enum class StructuringElement { ball, cube };

struct Morphology {
  int radius = 1;  //!< voxels, >= 1
  StructuringElement element = StructuringElement::ball;
  int threads = 1;  //!< lines are independent: the result does not depend on it
};

struct MorphologyResult {
  std::size_t added = 0;    //!< voxels that became inside
  std::size_t removed = 0;  //!< voxels that became outside
};

//! \pre is_mask(volume). \throw UsageError when it is not a mask; the others throw the same.
MorphologyResult dilate_mask(Volume& volume, const Morphology& params);
MorphologyResult erode_mask(Volume& volume, const Morphology& params);
MorphologyResult close_mask(Volume& volume, const Morphology& params);
MorphologyResult open_mask(Volume& volume, const Morphology& params);

}  // namespace core
