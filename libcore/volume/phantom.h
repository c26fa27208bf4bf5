#pragma once
//! \file A synthetic abdomen-like phantom with MR-like intensities: ellipsoidal organs inside a body,
//! sharp boundaries, additive Gaussian noise. It gives the pipeline a scan to read, threshold and
//! split into components without any patient data, and its true labels to judge the result by.
//!
//! Organs (label: intensity of a T1-like scan, arbitrary units), all inside the body and apart from
//! each other, so each is one threshold window wide of the others:
//!   1 body 300, 2 liver 600 (with a "lesion" of label 3's intensity inside it), 3 spleen 900,
//!   4 kidneys 1200 (two separate ellipsoids), 0 background (air) 20.
//! The lesion is a 4 mm sphere counted as label 3 in the truth: thresholding the spleen window picks
//! it too, and --keep-largest (connected components) is what removes it.
//! Placement scales with the field of view, so smaller or larger grids keep the same anatomy.

#include <array>
#include <cstdint>

#include "libcore/volume/dense_volume.h"

namespace core {

struct PhantomParams {
  std::array<int, 3> size{96, 96, 48};          //!< voxels along i, j, k (>= 8 each)
  std::array<double, 3> spacing{1.5, 1.5, 1.5};  //!< mm
  double noise = 30;                             //!< standard deviation of the Gaussian noise, >= 0
  std::uint64_t seed = 1;                        //!< the same seed gives the same voxels on every platform
};

struct PhantomOrgan {
  int label;
  const char* name;
  float intensity;
};

//! The organs of the phantom, in label order (body first); background is label 0 at intensity 20.
const std::array<PhantomOrgan, 4>& phantom_organs();

//! Intensity of the air around the body.
constexpr float kPhantomBackground = 20.0f;

//! The true labels (kind labels) of the phantom: voxel centres inside an organ get its label.
//! Geometry: axial, identity direction, centred on the world origin.
//! \throw core::UsageError for a size below 8 voxels or a non-positive spacing
DenseVolume phantom_labels(const PhantomParams& params);

//! The scan (kind image): each voxel the intensity of its true label plus Gaussian noise drawn
//! from a counter-based generator (SplitMix64 of seed and voxel index, Box-Muller), so the result
//! does not depend on the order voxels are visited in. Values are rounded to whole numbers and
//! clamped at 0, as a scanner stores magnitudes.
//! Metadata: modality MR, series_description "medmesh phantom".
DenseVolume phantom_image(const DenseVolume& labels, const PhantomParams& params);

}  // namespace core
