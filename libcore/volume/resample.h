#pragma once
//! \file Isotropic resampling: a new lattice with the same origin and direction and `spacing` mm on
//! every axis, covering the input from its first voxel centre to its last: floor((N - 1) s / spacing) + 1
//! voxels along an axis of N voxels of s mm. Output voxel o samples the input at the continuous index
//! o * spacing / s, trilinearly for images (the input's 8 surrounding voxels, weights in double, rounded
//! to float), nearest voxel for labels (index rounded half up), so a labels volume stays labels.
//! A linear function of position is reproduced exactly (up to rounding) wherever it is sampled.

#include "libcore/volume/volume.h"

namespace core {

//! \brief Resamples `volume` in place to `spacing` mm on every axis.
//! \throw UsageError when spacing is not > 0, or the result would have more than 2^31 voxels
void resample_isotropic(Volume& volume, double spacing, int threads = 1);

}  // namespace core
