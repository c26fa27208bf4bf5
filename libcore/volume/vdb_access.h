#pragma once
//! \file Internal: the OpenVDB grid behind a core::Volume, for the few .cpp files in libcore/ and
//! formats/ that need it (formats/vdb.cpp; segmentation and isosurfaces later). It includes OpenVDB,
//! whose headers are heavy: include it from .cpp files only, never from a public header.

#include <openvdb/openvdb.h>

#include <map>
#include <string>

#include "libcore/volume/volume.h"

namespace core {

//! Calls openvdb::initialize() once per process; safe from any thread.
void ensure_openvdb();

struct VdbAccess {
  //! The grid behind `volume`: an openvdb::FloatGrid for images, an openvdb::Int32Grid for labels.
  //! Its transform is the volume's geometry (index -> world mm); changing it through this pointer
  //! is the caller's responsibility to keep consistent (prefer Volume::set_geometry).
  static openvdb::GridBase::Ptr grid(Volume& volume);
  static openvdb::GridBase::ConstPtr grid(const Volume& volume);
  //! Null when the volume holds labels.
  static openvdb::FloatGrid::Ptr image_grid(Volume& volume);
  //! Null when the volume holds an image.
  static openvdb::Int32Grid::Ptr label_grid(Volume& volume);

  //! Wraps `grid` (FloatGrid or Int32Grid, background 0) as a Volume; the grid's transform is
  //! replaced by `geometry`'s. \throw InputError for another grid type or a singular geometry
  static Volume make(openvdb::GridBase::Ptr grid, const GridGeometry& geometry,
                     std::map<std::string, std::string> metadata);

  //! The affine index -> world transform of `geometry`: world = origin + direction diag(spacing) ijk.
  //! \throw InputError when the matrix is singular or not finite
  static openvdb::math::Transform::Ptr transform_of(const GridGeometry& geometry);
};

}  // namespace core
