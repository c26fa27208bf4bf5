#include "libcore/volume/volume.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>
#include <openvdb/tools/Dense.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "libcore/errors.h"
#include "libcore/util/loader_pages.h"
#include "libcore/volume/held_bytes.h"
#include "libcore/volume/leaf_store.h"
#include "libcore/volume/vdb_access.h"

namespace core {

struct Volume::Impl {
  VolumeKind kind = VolumeKind::image;
  ValueType type = ValueType::float32;
  GridGeometry geometry;
  std::map<std::string, std::string> metadata;
  // Of `type`. A volume from VolumeBuilder holds its values in `store` until the grid is asked for
  // (the .vdb writer streams the store without building the grid).
  mutable openvdb::GridBase::Ptr grid;
  mutable std::unique_ptr<LeafStore> store;
  mutable std::mutex mutex;

  const openvdb::GridBase::Ptr& materialized() const {
    std::lock_guard<std::mutex> lock(mutex);
    if (!grid) {
      grid = store->take_grid();
      store.reset();
      grid->setTransform(VdbAccess::transform_of(geometry));
    }
    return grid;
  }
  const LeafStore* pending() const {
    std::lock_guard<std::mutex> lock(mutex);
    return grid ? nullptr : store.get();
  }
};

const char* name_of(ValueType type) {
  switch (type) {
    case ValueType::float32:
      return "float32";
    case ValueType::int32:
      return "int32";
    case ValueType::int16:
      return "int16";
    case ValueType::uint16:
      return "uint16";
    case ValueType::uint8:
      return "uint8";
  }
  return "?";
}

std::size_t size_of(ValueType type) {
  switch (type) {
    case ValueType::int16:
    case ValueType::uint16:
      return 2;
    case ValueType::uint8:
      return 1;
    case ValueType::float32:
    case ValueType::int32:
      break;
  }
  return 4;
}

namespace {

struct WholeRange {
  double low, high;
};

WholeRange whole_range(ValueType type) {
  switch (type) {
    case ValueType::int32:
      return {-2147483648.0, 2147483647.0};
    case ValueType::int16:
      return {-32768.0, 32767.0};
    case ValueType::uint16:
      return {0.0, 65535.0};
    case ValueType::uint8:
      return {0.0, 255.0};
    case ValueType::float32:
      break;
  }
  return {-16777216.0, 16777216.0};  // the whole numbers float32 holds without a gap
}

}  // namespace

bool holds(ValueType wider, ValueType type) {
  if (wider == type) return true;
  if (type == ValueType::float32) return false;
  const WholeRange a = whole_range(wider), b = whole_range(type);
  return a.low <= b.low && b.high <= a.high;
}

bool holds(ValueType type, double value) {
  if (type == ValueType::float32) return static_cast<double>(static_cast<float>(value)) == value;
  const WholeRange r = whole_range(type);
  return r.low <= value && value <= r.high && value == std::floor(value);
}

void ensure_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] {
    openvdb::initialize();
    if (!Int16Grid::isRegistered()) Int16Grid::registerGrid();
    if (!UInt16Grid::isRegistered()) UInt16Grid::registerGrid();
    if (!UInt8Grid::isRegistered()) UInt8Grid::registerGrid();
    // libopenvdb's 22 MB symbol-name table was read to bind it and is not needed again: without this
    // it stays resident beside every volume (a sixth of a 512x512x400 CT's int16 grid).
    release_loader_pages();
  });
}

std::optional<ValueType> value_type_of(const openvdb::GridBase& grid) {
  if (grid.isType<openvdb::FloatGrid>()) return ValueType::float32;
  if (grid.isType<openvdb::Int32Grid>()) return ValueType::int32;
  if (grid.isType<Int16Grid>()) return ValueType::int16;
  if (grid.isType<UInt16Grid>()) return ValueType::uint16;
  if (grid.isType<UInt8Grid>()) return ValueType::uint8;
  return std::nullopt;
}

namespace {

openvdb::CoordBBox extent_of(const GridGeometry& geometry) {
  return openvdb::CoordBBox(openvdb::Coord(0, 0, 0),
                            openvdb::Coord(geometry.size[0] - 1, geometry.size[1] - 1, geometry.size[2] - 1));
}

bool is_empty(const GridGeometry& geometry) {
  return geometry.size[0] <= 0 || geometry.size[1] <= 0 || geometry.size[2] <= 0;
}

// DenseVolume stores i fastest, which is OpenVDB's LayoutXYZ. copyFromDense only reads, but
// tools::Dense wants a mutable pointer, hence the const_cast.
template <class GridT, class T>
typename GridT::Ptr grid_from(const std::vector<T>& values, const GridGeometry& geometry) {
  auto grid = GridT::create(T(0));
  if (is_empty(geometry)) return grid;
  openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(extent_of(geometry), const_cast<T*>(values.data()));
  // Tolerance 0: exactly the voxels equal to the background are left out.
  openvdb::tools::copyFromDense(dense, *grid, T(0));
  return grid;
}

template <class GridT, class T>
void copy_to(const GridT& grid, const GridGeometry& geometry, std::vector<T>& values) {
  values.assign(geometry.voxel_count(), T(0));
  if (is_empty(geometry)) return;
  openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(extent_of(geometry), values.data());
  openvdb::tools::copyToDense(grid, dense);
}

template <class GridT>
ValueRange range_of(const GridT& grid, const GridGeometry& geometry) {
  ValueRange range;
  const openvdb::Index64 stored = grid.tree().activeVoxelCount();
  if (stored == 0) return range;
  const auto minmax = openvdb::tools::minMax(grid.tree());
  range.min = static_cast<double>(minmax.min());
  range.max = static_cast<double>(minmax.max());
  if (stored < geometry.voxel_count()) {  // some voxels are background
    range.min = std::min(range.min, 0.0);
    range.max = std::max(range.max, 0.0);
  }
  return range;
}

}  // namespace

openvdb::math::Transform::Ptr VdbAccess::transform_of(const GridGeometry& g) {
  // OpenVDB multiplies row vectors: world = (i, j, k, 1) * M, so row a of M is axis a scaled by its
  // spacing, and the last row is the origin.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 0; c < 3; ++c)
      m(axis, c) = g.direction[static_cast<std::size_t>(c * 3 + axis)] * g.spacing[static_cast<std::size_t>(axis)];
  for (int c = 0; c < 3; ++c) m(3, c) = g.origin[static_cast<std::size_t>(c)];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m(r, c))) throw InputError("volume geometry is not finite");
  const double determinant = m.getMat3().det();
  if (!(std::abs(determinant) > 1e-300))
    throw InputError("volume geometry is singular (zero spacing or parallel axes)");
  try {
    return openvdb::math::Transform::createLinearTransform(m);
  } catch (const openvdb::Exception& error) {
    throw InputError(std::string("volume geometry is not an affine map: ") + error.what());
  }
}

Volume::Volume() : impl_(std::make_unique<Impl>()) { impl_->grid = openvdb::FloatGrid::create(0.0f); }
Volume::Volume(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Volume::~Volume() = default;
Volume::Volume(Volume&&) noexcept = default;
Volume& Volume::operator=(Volume&&) noexcept = default;

Volume::Volume(const Volume& other) : impl_(std::make_unique<Impl>()) {
  impl_->kind = other.impl_->kind;
  impl_->type = other.impl_->type;
  impl_->geometry = other.impl_->geometry;
  impl_->metadata = other.impl_->metadata;
  impl_->grid = other.impl_->materialized()->deepCopyGrid();
}

Volume& Volume::operator=(const Volume& other) {
  if (this != &other) *this = Volume(other);
  return *this;
}

Volume Volume::from_dense(const DenseVolume& dense) {
  ensure_openvdb();
  const GridGeometry& g = dense.geometry;
  if (g.size[0] < 0 || g.size[1] < 0 || g.size[2] < 0) throw InputError("volume has a negative size");
  const std::size_t expected = g.voxel_count();
  const std::size_t actual = dense.kind == VolumeKind::image ? dense.image.size() : dense.labels.size();
  if (actual != expected)
    throw InputError("volume holds " + std::to_string(actual) + " values, its size needs " + std::to_string(expected));

  auto impl = std::make_unique<Impl>();
  impl->kind = dense.kind;
  impl->metadata = dense.metadata;
  if (dense.kind == VolumeKind::image) {
    impl->grid = grid_from<openvdb::FloatGrid>(dense.image, g);
  } else {
    impl->type = ValueType::int32;
    impl->grid = grid_from<openvdb::Int32Grid>(dense.labels, g);
  }
  Volume volume(std::move(impl));
  volume.set_geometry(g);
  return volume;
}

DenseVolume Volume::to_dense() const {
  DenseVolume dense;
  dense.geometry = impl_->geometry;
  dense.kind = impl_->kind;
  dense.metadata = impl_->metadata;
  with_grid(*this, [&](const auto& grid) {
    if (impl_->kind == VolumeKind::image) {
      copy_to(grid, impl_->geometry, dense.image);
    } else {
      copy_to(grid, impl_->geometry, dense.labels);
    }
  });
  return dense;
}

VolumeKind Volume::kind() const { return impl_->kind; }
ValueType Volume::value_type() const { return impl_->type; }
const GridGeometry& Volume::geometry() const { return impl_->geometry; }

void Volume::set_geometry(const GridGeometry& geometry) {
  auto transform = VdbAccess::transform_of(geometry);
  if (!impl_->pending()) impl_->grid->setTransform(transform);
  impl_->geometry = geometry;
}

const std::map<std::string, std::string>& Volume::metadata() const { return impl_->metadata; }
std::map<std::string, std::string>& Volume::metadata() { return impl_->metadata; }

std::size_t Volume::stored_voxels() const {
  if (const LeafStore* store = impl_->pending()) return static_cast<std::size_t>(store->summary().active_voxels);
  return static_cast<std::size_t>(impl_->grid->activeVoxelCount());
}

std::size_t Volume::memory_bytes() const {
  if (const LeafStore* store = impl_->pending()) return static_cast<std::size_t>(store->summary().memory_bytes);
  return static_cast<std::size_t>(impl_->grid->memUsage());
}

std::size_t held_bytes(const Volume& volume) {
  if (const LeafStore* store = VdbAccess::pending_store(volume)) return store->held_bytes();
  return static_cast<std::size_t>(VdbAccess::grid(volume)->memUsage());
}

std::size_t Volume::dense_bytes() const { return impl_->geometry.voxel_count() * size_of(impl_->type); }

ValueRange Volume::value_range() const {
  return with_grid(*this, [&](const auto& grid) { return range_of(grid, impl_->geometry); });
}

std::map<std::int32_t, std::size_t> Volume::label_counts() const {
  std::map<std::int32_t, std::size_t> counts;
  if (impl_->kind != VolumeKind::labels) return counts;
  // Runs of equal values are common in label maps: accumulate them before touching the map.
  std::int32_t current = 0;
  std::size_t run = 0;
  const auto& labels = *openvdb::GridBase::constGrid<openvdb::Int32Grid>(impl_->materialized());
  for (auto it = labels.tree().cbeginValueOn(); it; ++it) {
    const std::int32_t value = *it;
    const std::size_t n = it.isVoxelValue() ? 1 : static_cast<std::size_t>(it.getVoxelCount());
    if (value != current) {
      if (current != 0 && run > 0) counts[current] += run;
      current = value;
      run = 0;
    }
    run += n;
  }
  if (current != 0 && run > 0) counts[current] += run;
  return counts;
}

double Volume::value(int i, int j, int k) const {
  const GridGeometry& g = impl_->geometry;
  if (i < 0 || j < 0 || k < 0 || i >= g.size[0] || j >= g.size[1] || k >= g.size[2]) return 0;
  const openvdb::Coord ijk(i, j, k);
  return with_grid(*this, [&](const auto& grid) { return static_cast<double>(grid.getConstAccessor().getValue(ijk)); });
}

openvdb::GridBase::Ptr VdbAccess::grid(Volume& volume) { return volume.impl_->materialized(); }
openvdb::GridBase::ConstPtr VdbAccess::grid(const Volume& volume) { return volume.impl_->materialized(); }
const LeafStore* VdbAccess::pending_store(const Volume& volume) { return volume.impl_->pending(); }
openvdb::FloatGrid::Ptr VdbAccess::image_grid(Volume& volume) {
  return volume.impl_->type == ValueType::float32
             ? openvdb::GridBase::grid<openvdb::FloatGrid>(volume.impl_->materialized())
             : nullptr;
}
openvdb::Int32Grid::Ptr VdbAccess::label_grid(Volume& volume) {
  return volume.impl_->kind == VolumeKind::labels
             ? openvdb::GridBase::grid<openvdb::Int32Grid>(volume.impl_->materialized())
             : nullptr;
}

openvdb::FloatGrid::ConstPtr VdbAccess::float_image(const Volume& volume) {
  if (volume.kind() != VolumeKind::image) throw std::logic_error("float_image of a labels volume");
  return with_grid(volume, [](const auto& grid) -> openvdb::FloatGrid::ConstPtr {
    using GridT = std::decay_t<decltype(grid)>;
    if constexpr (std::is_same_v<GridT, openvdb::FloatGrid>) {
      return openvdb::GridBase::constGrid<openvdb::FloatGrid>(grid.copyGrid());  // shares the tree
    } else {
      // Leaf by leaf, tile by tile: the same topology, each value converted (exactly).
      auto floats = openvdb::FloatGrid::create(0.0f);
      floats->setTransform(grid.transform().copy());
      floats->tree().topologyUnion(grid.tree());
      auto into = floats->getAccessor();
      for (auto it = grid.tree().cbeginLeaf(); it; ++it) {
        auto* leaf = into.probeLeaf(it->origin());
        for (openvdb::Index n = 0; n < GridT::TreeType::LeafNodeType::SIZE; ++n)
          leaf->setValueOnly(n, static_cast<float>(it->getValue(n)));
      }
      auto tile = floats->tree().beginValueOn();
      tile.setMaxDepth(openvdb::FloatTree::ValueOnIter::LEAF_DEPTH - 1);
      const auto from = grid.getConstAccessor();
      for (; tile; ++tile) tile.setValue(static_cast<float>(from.getValue(tile.getCoord())));
      return floats;
    }
  });
}

Volume VdbAccess::make(openvdb::GridBase::Ptr grid, const GridGeometry& geometry,
                       std::map<std::string, std::string> metadata) {
  ensure_openvdb();
  const std::optional<ValueType> type = grid ? value_type_of(*grid) : std::nullopt;
  if (!type)
    throw InputError("grid type " + (grid ? grid->type() : std::string("null")) +
                     " is none of float, int32, int16, uint16, uint8");
  auto impl = std::make_unique<Volume::Impl>();
  impl->type = *type;
  impl->kind = *type == ValueType::int32 ? VolumeKind::labels : VolumeKind::image;
  impl->grid = grid;
  impl->metadata = std::move(metadata);
  Volume volume(std::move(impl));
  volume.set_geometry(geometry);
  return volume;
}

Volume VdbAccess::make(std::unique_ptr<LeafStore> store, const GridGeometry& geometry,
                       std::map<std::string, std::string> metadata) {
  auto impl = std::make_unique<Volume::Impl>();
  impl->type = store->type();
  impl->kind = impl->type == ValueType::int32 ? VolumeKind::labels : VolumeKind::image;
  impl->store = std::move(store);
  impl->metadata = std::move(metadata);
  Volume volume(std::move(impl));
  volume.set_geometry(geometry);
  return volume;
}

}  // namespace core
