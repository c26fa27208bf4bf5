#pragma once
//! \file Filling the cavities of a mask: background regions that no path of background voxels joins
//! to the outside (the background around the volume's extent) become inside (255). A dent open to the
//! outside, or a region open through the volume's border, is not a cavity.

#include <cstddef>

#include "libcore/volume/neighbourhood.h"
#include "libcore/volume/volume.h"

namespace core {

struct FillHolesResult {
  std::size_t holes = 0;   //!< cavities filled
  std::size_t voxels = 0;  //!< voxels that became inside
};

//! \brief Fills the cavities; background voxels connect through `connectivity` (6 by default in volseg,
//!   as scipy's binary_fill_holes: a cavity whose only ways out are through edges or corners is
//!   filled; with 26 it is not).
//! \throw UsageError when `volume` is not a mask (is_mask)
FillHolesResult fill_holes(Volume& volume, Connectivity3D connectivity);

}  // namespace core
