#pragma once
//! \file MetaImage (ITK/VTK `.mhd` header + data file, or `.mha` with the data after the header).
//!
//! Reads: NDims 2 to 4 (2-D as one slice; the 4th axis is frames, see VolumeReadOptions::frame);
//! DimSize; ElementSpacing (else ElementSize, else 1); Offset / Origin / Position; TransformMatrix /
//! Orientation / Rotation (NDims x NDims, each consecutive group of NDims numbers is one voxel axis,
//! as ITK reads it); ElementType MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT,
//! MET_ULONG, MET_LONG (4 bytes in MetaIO), MET_ULONG_LONG, MET_LONG_LONG, MET_FLOAT, MET_DOUBLE;
//! BinaryData (True, or False for text numbers); BinaryDataByteOrderMSB / ElementByteOrderMSB;
//! CompressedData (zlib, e.g. `.zraw`); HeaderSize (bytes to skip, -1 = the data is the end of the
//! file); ElementNumberOfChannels 1; ElementDataFile LOCAL or a file name relative to the header;
//! Modality (MET_MOD_CT -> metadata modality CT).
//!
//! World coordinates are taken as the header states them: ITK writes MetaImage in LPS (patient)
//! millimetres, the convention every medmesh volume uses.
//! \bug ElementDataFile LIST and file-name patterns (one file per slice) are not supported

#include <string>

#include "formats/volume_options.h"
#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace formats {

//! \throw core::InputError / core::ParseError naming the header or data file and the line or byte:
//! missing files, malformed or unsupported fields, sizes over `options.max_voxels` (refused before
//! allocating), truncated or corrupt data
core::Volume read_metaimage_volume(const std::string& path, const VolumeReadOptions& options = {});
//! The same as a dense volume (every voxel), for callers that want one: the sparse volume is built
//! first, so this costs the sparse volume and the dense one.
core::DenseVolume read_metaimage(const std::string& path, const VolumeReadOptions& options = {});

}  // namespace formats
