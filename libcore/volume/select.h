#pragma once
//! \file Selecting voxels into a mask, the thesis' vtkImageThreshold with InValue 255 and OutValue 0:
//! the result is an image volume storing 255 at the selected voxels and nothing (0) elsewhere, so that
//! a blur followed by an isosurface at 127.5 means what it meant there.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "libcore/volume/volume.h"

namespace core {

//! The value the mask stores inside (vtkImageThreshold's InValue in the thesis).
constexpr float mask_inside = 255.0f;

//! Inclusive value range; the ends may be infinite.
struct ValueInterval {
  double low = 0;
  double high = 0;
};

//! Parses "L" or "L1,L2,..." (whole numbers). \throw UsageError naming `option` when malformed
std::vector<std::int32_t> parse_label_list(const std::string& text, const std::string& option = "--label");
//! Parses "LO:HI" (inclusive; an empty end is unbounded: "300:" is >= 300). \throw UsageError
ValueInterval parse_interval(const std::string& text, const std::string& option = "--threshold");

//! \brief The mask of the voxels whose label is one of `labels` (label 0 is the background: every
//!   voxel not stored). Geometry and metadata are kept.
//! \throw UsageError when `volume` is an image (use a threshold); InputError when a label is not in
//!   the volume, naming it and listing the labels present
Volume select_labels(const Volume& volume, const std::vector<std::int32_t>& labels);

//! \brief The mask of the voxels with low <= value <= high, on an image or a labels volume. When the
//!   range holds 0, the background voxels are selected too.
//! \note vtkImageThreshold first casts the ends to the voxel type (on integers 2.5 becomes 2);
//!   here values are compared with the ends as given.
//! \throw InputError when no voxel is selected, giving the volume's value range
Volume select_interval(const Volume& volume, const ValueInterval& range);

}  // namespace core
