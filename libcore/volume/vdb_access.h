#pragma once
//! \file Internal: the OpenVDB grid behind a core::Volume, for the few .cpp files in libcore/ and
//! formats/ that need it (formats/vdb.cpp; segmentation and isosurfaces later). It includes OpenVDB,
//! whose headers are heavy: include it from .cpp files only, never from a public header.

#include <openvdb/openvdb.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "libcore/util/type_tag.h"
#include "libcore/volume/volume.h"

namespace core {

class LeafStore;

//! Grids of 8- and 16-bit integer images. OpenVDB 10 has no such standard grid: these are its
//! standard 5-4-3 tree on another value type, registered by ensure_openvdb() under OpenVDB's own
//! type names ("Tree_int16_5_4_3"...). Other OpenVDB programs do not register them.
using Int16Grid = openvdb::Grid<openvdb::tree::Tree4<std::int16_t, 5, 4, 3>::Type>;
using UInt16Grid = openvdb::Grid<openvdb::tree::Tree4<std::uint16_t, 5, 4, 3>::Type>;
using UInt8Grid = openvdb::Grid<openvdb::tree::Tree4<std::uint8_t, 5, 4, 3>::Type>;

//! Calls openvdb::initialize() and registers the integer image grids, once per process; safe from
//! any thread.
void ensure_openvdb();

//! The value type of a grid medmesh stores, or nullopt for another grid type.
std::optional<ValueType> value_type_of(const openvdb::GridBase& grid);

struct VdbAccess {
  //! The grid behind `volume`: an openvdb::FloatGrid for images, an openvdb::Int32Grid for labels.
  //! Its transform is the volume's geometry (index -> world mm); changing it through this pointer
  //! is the caller's responsibility to keep consistent (prefer Volume::set_geometry).
  static openvdb::GridBase::Ptr grid(Volume& volume);
  static openvdb::GridBase::ConstPtr grid(const Volume& volume);
  //! Null unless the volume holds a float32 image.
  static openvdb::FloatGrid::Ptr image_grid(Volume& volume);
  //! The image as a float grid: its own grid when it is float32, else a float copy (same topology,
  //! exact values). \pre the volume holds an image
  static openvdb::FloatGrid::ConstPtr float_image(const Volume& volume);
  //! Null when the volume holds an image.
  static openvdb::Int32Grid::Ptr label_grid(Volume& volume);

  //! Wraps `grid` (background 0) as a Volume: an Int32Grid as labels, a FloatGrid, Int16Grid,
  //! UInt16Grid or UInt8Grid as an image; the grid's transform is replaced by `geometry`'s.
  //! \throw InputError for another grid type or a singular geometry
  static Volume make(openvdb::GridBase::Ptr grid, const GridGeometry& geometry,
                     std::map<std::string, std::string> metadata);
  //! A volume whose values stay in `store` until its grid is first asked for (grid() builds it).
  static Volume make(std::unique_ptr<LeafStore> store, const GridGeometry& geometry,
                     std::map<std::string, std::string> metadata);
  //! The store of a volume whose grid has not been built yet, else null: the .vdb writer streams it
  //! (leaf_store.h). Valid until the grid is built.
  static const LeafStore* pending_store(const Volume& volume);

  //! The affine index -> world transform of `geometry`: world = origin + direction diag(spacing) ijk.
  //! \throw InputError when the matrix is singular or not finite
  static openvdb::math::Transform::Ptr transform_of(const GridGeometry& geometry);
};

//! Calls f(TypeTag<GridT>{}) for the grid type that stores `type` and returns what f returns.
template <class F>
decltype(auto) with_grid_type(ValueType type, F&& f) {
  switch (type) {
    case ValueType::int32:
      return f(TypeTag<openvdb::Int32Grid>{});
    case ValueType::int16:
      return f(TypeTag<Int16Grid>{});
    case ValueType::uint16:
      return f(TypeTag<UInt16Grid>{});
    case ValueType::uint8:
      return f(TypeTag<UInt8Grid>{});
    case ValueType::float32:
      break;
  }
  return f(TypeTag<openvdb::FloatGrid>{});
}

//! Calls f(grid) with the volume's grid as its own type (openvdb::FloatGrid, Int32Grid, Int16Grid,
//! UInt16Grid or UInt8Grid) and returns what f returns: one generic lambda serves every type.
template <class F>
decltype(auto) with_grid(const Volume& volume, F&& f) {
  const openvdb::GridBase::ConstPtr grid = VdbAccess::grid(volume);
  return with_grid_type(volume.value_type(), [&](auto tag) -> decltype(auto) {
    return f(*openvdb::GridBase::constGrid<typename decltype(tag)::type>(grid));
  });
}

//! The same for a mutable volume: f gets a non-const grid.
template <class F>
decltype(auto) with_grid(Volume& volume, F&& f) {
  const openvdb::GridBase::Ptr grid = VdbAccess::grid(volume);
  return with_grid_type(volume.value_type(), [&](auto tag) -> decltype(auto) {
    return f(*openvdb::GridBase::grid<typename decltype(tag)::type>(grid));
  });
}

}  // namespace core
