#pragma once
//! \file OpenVDB `.vdb` volumes: one grid per file, "image" (FloatGrid) or "labels" (Int32Grid),
//! background 0.
//!
//! The grid transform is the affine map voxel index -> world mm (origin, direction cosines,
//! spacing) of the volume's GridGeometry. Grid metadata keeps the geometry as the source gave it
//! ("dimensions" Vec3i, "spacing" and "origin" Vec3d, "direction" as 9 numbers row-major, column c =
//! axis c), every entry of Volume::metadata() as a string (modality, source_format, segment.<label>
//! ...), "creator" = medmesh and its version, and "provenance" = the command line.
//!
//! Files are written through an openvdb::io::Stream, whose header carries a random UUID; the writer
//! replaces it by one derived from the rest of the file (a 128-bit hash), so the same volume gives the
//! same bytes and different contents still get different UUIDs.

#include <istream>
#include <ostream>
#include <string>

#include "libcore/volume/volume.h"

namespace formats {

struct VdbWriteOptions {
  std::string provenance;  //!< "medmesh X.Y.Z: TOOL ARGS..." (Args::provenance())
  //! The stream can seek back (a file): written straight through, without a copy of the file in
  //! memory. Otherwise (a pipe, stdout) the file is put together in memory first.
  bool is_seekable = false;
};

//! True when the file starts with the VDB magic number.
bool is_vdb_file(const std::string& path);

//! Reads a `.vdb` file ("-" = stdin). Geometry comes from the medmesh metadata when present and
//! consistent with the grid transform, otherwise from the (linear) transform itself.
//! \throw core::InputError naming the file: missing, not a VDB, no grid, several grids none of which is
//! "image" or "labels", a grid that is neither float nor int32, a non-linear transform
//! \bug grids from other programs with voxels at negative indices are refused (medmesh volumes index
//! from 0); a non-zero background is read as is (values of unstored voxels are then not 0)
core::Volume read_vdb(const std::string& path);
//! \param name the file name used in error messages
core::Volume read_vdb(std::istream& in, const std::string& name);

//! Writes `volume` atomically ("-" = stdout, refused when stdout is a terminal).
//! \throw core::OutputError when the file cannot be written
void write_vdb(const core::Volume& volume, const std::string& path, const VdbWriteOptions& options);
void write_vdb(const core::Volume& volume, std::ostream& out, const VdbWriteOptions& options);

}  // namespace formats
