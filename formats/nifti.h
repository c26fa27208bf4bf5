#pragma once
//! \file NIfTI-1 and NIfTI-2 (`.nii`, `.nii.gz`, `.hdr`/`.img` pairs, each possibly gzipped), and
//! Analyze 7.5 pairs (read with NIfTI's "method 1": spacing only).
//!
//! Parsed by hand on the header structs of Debian's libnifti2-dev (nifti1.h, nifti2.h): the library's
//! reader prints to stderr and loses where a file is broken; ours names the byte. Either byte order.
//!
//! Geometry: the sform when sform_code > 0 (it may hold shear), else the qform (quaternion, qfac, pixdim)
//! when qform_code > 0, else pixdim alone with the origin at 0. NIfTI's world is RAS+ (x to the right,
//! y to the front); it is converted to LPS (x and y negated), the patient frame of DICOM and of every
//! medmesh volume. xyzt_units metres and microns are converted to millimetres.
//!
//! Values: scl_slope / scl_inter applied when scl_slope is neither 0 nor (1 with inter 0), which makes
//! the volume an image. intent_code NIFTI_INTENT_LABEL or NEURONAME makes labels the default.
//! 4-D files: dim[4] > 1 frames, one read (VolumeReadOptions::frame, 0-based).
//! \bug complex, RGB, float128 and 1-bit data types and dim[5..7] > 1 (vector/tensor images) are refused

#include <string>

#include "formats/volume_options.h"
#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace formats {

//! \param path a `.nii`, `.nii.gz`, `.hdr`, `.hdr.gz`, `.img` or `.img.gz` (for a pair, either file)
//! \throw core::InputError / core::ParseError naming the file and byte: not NIfTI, unsupported data
//! type, sizes over `options.max_voxels` (refused before allocating), truncated or corrupt data
core::Volume read_nifti_volume(const std::string& path, const VolumeReadOptions& options = {});
//! The same as a dense volume (every voxel), for callers that want one: the sparse volume is built
//! first, so this costs the sparse volume and the dense one.
core::DenseVolume read_nifti(const std::string& path, const VolumeReadOptions& options = {});

}  // namespace formats
