#pragma once
//! \file Sub-sampling by whole factors with averaging, as VTK's vtkImageShrink3D with AveragingOn (the
//! thesis' optional step 4, "3 3 3"): output voxel o is the mean of the input voxels F*o .. F*o + F - 1
//! on each axis (summed in double in k, j, i order, rounded to float). The output has floor(N / F)
//! voxels per axis (the last N mod F input voxels are dropped), spacing x F, the same direction and,
//! as in VTK, the same origin: output voxel 0 sits where input voxel 0 was, not at the centre of the
//! block it averages.
//! \bug the VTK origin puts the averaged block's value (F - 1) / 2 voxels off its centre: a surface of
//!   the result is shifted by that much against the input (as it was in the thesis)

#include <array>

#include "libcore/volume/volume.h"

namespace core {

//! \brief Shrinks an image volume in place.
//! \throw UsageError for a labels volume, a factor below 1, or a factor larger than the axis
void shrink_mean(Volume& volume, const std::array<int, 3>& factors, int threads = 1);

}  // namespace core
