#pragma once
//! \file A sparse voxel volume: what `.vdb` files hold and what the volume tools compute on.
//!
//! Backed by an OpenVDB grid behind a pimpl, so this header carries no OpenVDB type; the few .cpp files
//! that need the grid reach it through vdb_access.h. A volume made by VolumeBuilder builds its grid
//! when first asked for it (any access but geometry, metadata, counts and writing a .vdb), from
//! values kept more compactly until then. Labels are int32; an image is float32, or, when
//! every value is a whole number that fits, uint8, int16 or uint16 (an 8- or 16-bit scan then costs
//! its own bytes, not 4 per voxel). Algorithms read any image type as floats (dense_block.h).
//! Background is 0 and is not stored: only voxels with a value other than 0 cost memory.
//! Voxel indices run over [0, size) on each axis; world positions (mm) follow GridGeometry.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "libcore/volume/dense_volume.h"

namespace core {

struct VdbAccess;

//! How a volume stores its voxel values. Labels are always int32; images any of the others.
enum class ValueType { float32, int32, int16, uint16, uint8 };
//! "float32", "int32", "int16", "uint16", "uint8".
const char* name_of(ValueType type);
//! Bytes per value.
std::size_t size_of(ValueType type);
//! Whether every value of `type` is exactly a value of `wider` (uint8 fits int16, int16 does not fit
//! uint16; every type fits float32 but int32, whose large values float32 rounds).
bool holds(ValueType wider, ValueType type);
//! Whether `value` is exactly a value of `type`.
bool holds(ValueType type, double value);

//! Smallest and largest voxel value over the whole extent (background 0 included when some voxel of
//! the extent is not stored). Both 0 for an empty volume.
struct ValueRange {
  double min = 0;
  double max = 0;
};

class Volume {
 public:
  //! An empty image volume of size 0 x 0 x 0.
  Volume();
  ~Volume();
  Volume(Volume&&) noexcept;
  Volume& operator=(Volume&&) noexcept;
  //! Deep copy (the grid is copied, not shared).
  Volume(const Volume& other);
  Volume& operator=(const Volume& other);

  //! Stores the voxels of `dense` that are not 0 (built leaf by leaf, in parallel): a float32 image or
  //! int32 labels.
  //! \throw InputError if the value array does not hold geometry.voxel_count() values
  static Volume from_dense(const DenseVolume& dense);
  //! Every voxel of the extent, background included (geometry.voxel_count() values); an integer
  //! image's values as floats (exact).
  DenseVolume to_dense() const;

  VolumeKind kind() const;
  //! int32 for labels; float32, int16, uint16 or uint8 for images.
  ValueType value_type() const;
  const GridGeometry& geometry() const;
  //! Replaces the geometry; the grid's index -> world transform follows.
  void set_geometry(const GridGeometry& geometry);
  //! Non-identifying facts about the source (see DenseVolume::metadata).
  const std::map<std::string, std::string>& metadata() const;
  std::map<std::string, std::string>& metadata();

  //! Voxels stored (OpenVDB's active voxels), i.e. not background.
  std::size_t stored_voxels() const;
  //! Bytes the grid occupies in memory (tree, nodes, transform).
  std::size_t memory_bytes() const;
  //! Bytes a dense array of the same extent would take, in the volume's value type.
  std::size_t dense_bytes() const;
  ValueRange value_range() const;
  //! Voxel count per label value other than 0 (labels volumes; empty for images).
  std::map<std::int32_t, std::size_t> label_counts() const;
  //! Value at a voxel (0 outside the extent or where nothing is stored).
  double value(int i, int j, int k) const;

 private:
  friend struct VdbAccess;

  struct Impl;
  explicit Volume(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace core
