#pragma once
//! \file NRRD (`.nrrd` with attached data, `.nhdr` with a detached data file), including 3D Slicer
//! segmentations (`.seg.nrrd`).
//!
//! Reads: NRRD0001..NRRD0005; dimension 2 to 4 (one non-spatial axis at most: a `kinds` entry such as
//! list/vector/time, or `none` in `space directions`, read one frame at a time, see
//! VolumeReadOptions::frame); every scalar type name of the spec (int8 ... uint64, float, double);
//! encoding raw, gzip/gz, ascii/text/txt; endian; line skip, byte skip (-1 = data at the end);
//! `data file` (relative to the header): one file, a pattern (`quarter.%d 1 93 1`: printf format
//! with one integer conversion, first, last, step[, subdim], VTK's headsq form) or `LIST [subdim]`
//! with one name per line after it; the files' data follow each other in order, equal parts, each
//! with the header's encoding and skips; a data file must be a regular file; `space` with `space directions` and `space origin`, or
//! per-axis `spacings`; `space units` mm, m, cm, um.
//!
//! World coordinates: converted to LPS (patient: x to the left, y to the back, z up), the frame DICOM
//! and every medmesh volume use. `space: right-anterior-superior` (RAS, 3D Slicer's world) negates x
//! and y, LAS negates y; LPS and spaces without a patient frame (scanner-xyz, 3D-right-handed) are
//! kept as given.
//!
//! Slicer segmentations: `Segment<N>_Name` / `Segment<N>_LabelValue` pairs (the label-map form)
//! become metadata "segment.<label>" = name, and the volume defaults to labels.
//! \bug encodings bzip2 and hex are not supported;
//! `axis mins` is ignored (use `space origin`)

#include <string>

#include "formats/volume_options.h"
#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace formats {

//! \throw core::InputError / core::ParseError naming the header or data file and the line or byte
core::Volume read_nrrd_volume(const std::string& path, const VolumeReadOptions& options = {});
//! The same as a dense volume (every voxel), for callers that want one: the sparse volume is built
//! first, so this costs the sparse volume and the dense one.
core::DenseVolume read_nrrd(const std::string& path, const VolumeReadOptions& options = {});

}  // namespace formats
