#pragma once
//! \file Separable Gaussian blur of an image volume, computed as VTK's vtkImageGaussianSmooth does
//! (the thesis' optional step 5), so that the same sigma and radius factor give the same values:
//! - the standard deviation sigma is in voxels, the same along i, j and k;
//! - the kernel radius is floor(sigma * radius_factor) voxels; the kernel samples exp(-x^2 / (2 sigma^2))
//!   at x = -radius..radius and is divided by its sum;
//! - at the border of the extent the kernel is cut to the voxels that exist and divided by the sum of
//!   what is left (no padding, no mirroring);
//! - the passes run along k, then j, then i, each rounding its result to float, with the sums in
//!   double in the kernel's order.
//! Only the voxels within reach of a stored voxel are computed; the rest stay 0 and unstored.

#include "libcore/volume/volume.h"

namespace core {

struct GaussianBlur {
  double sigma = 2.0;           //!< standard deviation, voxels, > 0
  double radius_factor = 1.5;   //!< kernel radius = floor(sigma * radius_factor) voxels (VTK's default 1.5)
  int threads = 1;              //!< lines are independent: the result does not depend on it
};

//! The kernel radius in voxels, as VTK computes it.
int gaussian_radius(const GaussianBlur& params);

//! \brief Blurs `volume` in place.
//! \throw UsageError when `volume` holds labels (select them first) or sigma or the factor is not > 0
void gaussian_blur(Volume& volume, const GaussianBlur& params);

}  // namespace core
