#include "libcore/volume/volume_builder.h"

#include <openvdb/openvdb.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/leaf_store.h"
#include "libcore/volume/vdb_access.h"

namespace core {

namespace {

// The narrowest integer image type that holds every value of `current` and whole numbers in
// [low, high]; float32 when none does (or when the values are not all whole).
ValueType wider_type(ValueType current, double low, double high, bool is_whole) {
  if (is_whole)
    for (ValueType candidate : {ValueType::uint8, ValueType::int16, ValueType::uint16})
      if (holds(candidate, current) && holds(candidate, low) && holds(candidate, high)) return candidate;
  return ValueType::float32;
}

}  // namespace

// The values go into a LeafStore, which costs their own bytes (OpenVDB's leaves add 128 bytes to
// each 8^3 block); the Volume made from it builds the grid when one is asked for, and the .vdb
// writer streams it without building one.
struct VolumeBuilder::Impl {
  GridGeometry geometry;
  VolumeKind kind = VolumeKind::image;
  std::unique_ptr<LeafStore> store;
  std::vector<bool> is_added;  // per slab

  ValueType type() const { return store->type(); }

  void check_slab(int k0, int depth) {
    const int nz = geometry.size[2];
    if (k0 < 0 || k0 >= nz || k0 % slab_depth != 0 || depth <= 0 || depth > slab_depth ||
        (depth < slab_depth && k0 + depth != nz) || k0 + depth > nz)
      throw std::logic_error("VolumeBuilder: slab " + std::to_string(k0) + "+" + std::to_string(depth) +
                             " is not a slab of " + std::to_string(nz) + " slices");
    const std::size_t slab = static_cast<std::size_t>(k0 / slab_depth);
    if (is_added[slab]) throw std::logic_error("VolumeBuilder: slab " + std::to_string(k0) + " added twice");
    is_added[slab] = true;
  }
};

VolumeBuilder::VolumeBuilder(const GridGeometry& geometry, VolumeKind kind, ValueType type)
    : impl_(std::make_unique<Impl>()) {
  ensure_openvdb();
  for (int a = 0; a < 3; ++a)
    if (geometry.size[static_cast<std::size_t>(a)] < 0) throw InputError("volume has a negative size");
  if ((kind == VolumeKind::labels) != (type == ValueType::int32))
    throw std::logic_error(std::string("VolumeBuilder: ") + name_of(type) + " values for " +
                           (kind == VolumeKind::labels ? "labels" : "an image"));
  VdbAccess::transform_of(geometry);  // a singular geometry fails here, before any reading
  impl_->geometry = geometry;
  impl_->kind = kind;
  impl_->store = std::make_unique<LeafStore>(geometry, type);
  impl_->is_added.assign(static_cast<std::size_t>((geometry.size[2] + slab_depth - 1) / slab_depth), false);
}

VolumeBuilder::VolumeBuilder(const GridGeometry& geometry, VolumeKind kind)
    : VolumeBuilder(geometry, kind, kind == VolumeKind::labels ? ValueType::int32 : ValueType::float32) {}

VolumeBuilder::~VolumeBuilder() = default;

VolumeKind VolumeBuilder::kind() const { return impl_->kind; }
ValueType VolumeBuilder::value_type() const { return impl_->type(); }
const GridGeometry& VolumeBuilder::geometry() const { return impl_->geometry; }

void VolumeBuilder::add_slab(int k0, int depth, const float* values) {
  if (impl_->kind != VolumeKind::image) throw std::logic_error("VolumeBuilder: float slab for a labels volume");
  impl_->check_slab(k0, depth);
  const ValueType type = impl_->type();
  if (type != ValueType::float32) {
    // An integer image takes the slab when its type holds every value; else it widens first.
    const std::size_t n = static_cast<std::size_t>(impl_->geometry.size[0]) *
                          static_cast<std::size_t>(impl_->geometry.size[1]) * static_cast<std::size_t>(depth);
    float low = 0, high = 0;
    bool is_whole = true;
    for (std::size_t i = 0; i < n; ++i) {
      const float v = values[i];
      low = std::min(low, v);
      high = std::max(high, v);
      is_whole = is_whole && v == std::floor(v);  // false for NaN and infinities too
    }
    if (std::isnan(low) || std::isnan(high)) is_whole = false;
    const double lo = static_cast<double>(low), hi = static_cast<double>(high);
    if (!is_whole || !holds(type, lo) || !holds(type, hi)) impl_->store->convert_to(wider_type(type, lo, hi, is_whole));
  }
  impl_->store->add_slab(k0, depth, values);
}

void VolumeBuilder::add_slab(int k0, int depth, const std::int32_t* values) {
  if (impl_->kind != VolumeKind::labels) throw std::logic_error("VolumeBuilder: int32 slab for an image volume");
  impl_->check_slab(k0, depth);
  impl_->store->add_slab(k0, depth, values);
}

void VolumeBuilder::make_image(ValueType type) {
  if (impl_->kind == VolumeKind::image) return;
  if (type == ValueType::int32) throw std::logic_error("VolumeBuilder: an int32 image");
  // The labels so far must fit `type`; a value that does not widens it as a slab would.
  const ValueRange range = impl_->store->value_range();
  if (!holds(type, range.min) || !holds(type, range.max)) type = wider_type(type, range.min, range.max, true);
  impl_->store->convert_to(type);
  impl_->kind = VolumeKind::image;
}

void VolumeBuilder::fill_slices(int k0, int k1, double value) {
  const GridGeometry& g = impl_->geometry;
  if (k1 <= k0 || value == 0 || g.size[0] <= 0 || g.size[1] <= 0) return;
  if (impl_->kind == VolumeKind::image && !holds(impl_->type(), value))
    impl_->store->convert_to(
        wider_type(impl_->type(), std::min(value, 0.0), std::max(value, 0.0), value == std::floor(value)));
  impl_->store->fill(openvdb::CoordBBox(openvdb::Coord(0, 0, k0), openvdb::Coord(g.size[0] - 1, g.size[1] - 1, k1 - 1)),
                     value);
}

Volume VolumeBuilder::finish(std::map<std::string, std::string> metadata) {
  return VdbAccess::make(std::move(impl_->store), impl_->geometry, std::move(metadata));
}

namespace {

template <class From, class To>
Volume convert_slabs(const Volume& volume, VolumeKind kind, const std::string& path) {
  VolumeBuilder builder(volume.geometry(), kind);
  std::vector<To> slab;
  const GridGeometry& g = volume.geometry();
  for_each_slab(volume, extent_box(g), VolumeBuilder::slab_depth, [&](const DenseBlock<From>& block) {
    slab.resize(block.values.size());
    for (std::size_t n = 0; n < slab.size(); ++n) {
      const From v = block.values[n];
      if constexpr (std::is_same_v<To, std::int32_t>) {
        if (!(v == std::floor(v)) || v < -2147483648.0f || v >= 2147483648.0f) {
          const std::size_t plane = static_cast<std::size_t>(g.size[0]) * static_cast<std::size_t>(g.size[1]);
          const std::size_t i = n % static_cast<std::size_t>(g.size[0]);
          const std::size_t j = (n % plane) / static_cast<std::size_t>(g.size[0]);
          const std::size_t k = static_cast<std::size_t>(block.box.first[2]) + n / plane;
          throw InputError("value " + std::to_string(v) + " at voxel (" + std::to_string(i) + ", " + std::to_string(j) +
                               ", " + std::to_string(k) + ") is not an int32 label (read it as an image)",
                           {path});
        }
      }
      slab[n] = static_cast<To>(v);
    }
    builder.add_slab(block.box.first[2], block.box.size(2), slab.data());
  });
  return builder.finish(volume.metadata());
}

}  // namespace

Volume converted(Volume volume, VolumeKind kind, const std::string& path) {
  if (volume.kind() == kind) return volume;
  if (kind == VolumeKind::image) return convert_slabs<std::int32_t, float>(volume, kind, path);
  return convert_slabs<float, std::int32_t>(volume, kind, path);
}

Volume as_float32(Volume volume) {
  if (volume.kind() != VolumeKind::image || volume.value_type() == ValueType::float32) return volume;
  openvdb::FloatGrid::ConstPtr floats = VdbAccess::float_image(volume);  // a grid of its own
  return VdbAccess::make(std::const_pointer_cast<openvdb::FloatGrid>(floats), volume.geometry(), volume.metadata());
}

}  // namespace core
