#include "libcore/volume/volume_builder.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>
#include <openvdb/tools/Prune.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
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

// `from`'s tree moved into a grid of another value type, leaf by leaf: each leaf is freed as soon as
// its copy exists, so the conversion costs one leaf beside the two grids' shared total.
template <class ToGrid, class FromGrid>
typename ToGrid::Ptr moved_into(FromGrid& from) {
  using To = typename ToGrid::ValueType;
  using FromLeaf = typename FromGrid::TreeType::LeafNodeType;
  using ToLeaf = typename ToGrid::TreeType::LeafNodeType;
  auto to = ToGrid::create(To(0));
  std::vector<FromLeaf*> leaves;
  leaves.reserve(from.tree().leafCount());
  from.tree().stealNodes(leaves);
  for (FromLeaf* leaf : leaves) {
    auto* copy = new ToLeaf(leaf->origin(), To(0));
    for (openvdb::Index n = 0; n < FromLeaf::SIZE; ++n) copy->setValueOnly(n, static_cast<To>(leaf->getValue(n)));
    copy->setValueMask(leaf->getValueMask());
    to->tree().addLeaf(copy);
    delete leaf;
  }
  for (auto tile = from.tree().cbeginValueOn(); tile; ++tile)  // only tiles are left
    to->tree().addTile(static_cast<openvdb::Index>(tile.getLevel()), tile.getCoord(), static_cast<To>(*tile), true);
  from.tree().clear();
  return to;
}

}  // namespace

struct VolumeBuilder::Impl {
  GridGeometry geometry;
  VolumeKind kind = VolumeKind::image;
  ValueType type = ValueType::float32;
  openvdb::GridBase::Ptr grid;
  std::vector<bool> is_added;  // per slab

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

  template <class F>
  decltype(auto) with_typed_grid(F&& f) {
    return with_grid_type(type, [&](auto tag) -> decltype(auto) {
      using GridT = typename decltype(tag)::type;
      return f(*openvdb::GridBase::grid<GridT>(grid));
    });
  }

  // The grid, turned into a grid of `to` (which holds every value of the current type).
  void convert_to(ValueType to) {
    if (to == type) return;
    openvdb::GridBase::Ptr converted = with_typed_grid([&](auto& from) {
      return with_grid_type(
          to, [&](auto tag) -> openvdb::GridBase::Ptr { return moved_into<typename decltype(tag)::type>(from); });
    });
    grid = converted;
    type = to;
  }

  // Leaves are made on every core, then inserted in a fixed order: the tree is the same on any number
  // of threads. As copyFromDense does (with tolerance 0): voxels equal to 0 are not stored, and a
  // leaf whose voxels all hold one value becomes a tile. Done here rather than by copyFromDense,
  // whose registered ValueAccessor trips UBSan inside TBB's hash map (a marker pointer cast) in the
  // sanitized fuzz builds. `T` is the slab's type; the grid's values are `static_cast`s of them.
  template <class GridT, class T>
  void add(GridT& into, int k0, int depth, const T* values) {
    using LeafT = typename GridT::TreeType::LeafNodeType;
    using V = typename GridT::ValueType;
    const int nx = geometry.size[0], ny = geometry.size[1];
    const int dim = static_cast<int>(LeafT::DIM);
    const int columns = (nx + dim - 1) / dim, rows = (ny + dim - 1) / dim;
    struct Block {
      LeafT* leaf = nullptr;
      bool is_tile = false;
      V tile_value{};
    };
    std::vector<Block> blocks(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        const int x0 = static_cast<int>(b % static_cast<std::size_t>(columns)) * dim;
        const int y0 = static_cast<int>(b / static_cast<std::size_t>(columns)) * dim;
        auto leaf = std::make_unique<LeafT>(openvdb::Coord(x0, y0, k0), V(0), false);
        bool is_stored = false;
        for (int z = 0; z < depth; ++z)
          for (int y = 0; y < std::min(dim, ny - y0); ++y) {
            const T* row = values + static_cast<std::size_t>(x0) +
                           static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y0 + y) +
                                                           static_cast<std::size_t>(ny) * static_cast<std::size_t>(z));
            for (int x = 0; x < std::min(dim, nx - x0); ++x)
              if (row[x] != T(0)) {
                leaf->setValueOn(LeafT::coordToOffset(openvdb::Coord(x, y, z)), static_cast<V>(row[x]));
                is_stored = true;
              }
          }
        if (!is_stored) continue;
        V value{};
        bool is_active = false;
        if (leaf->isConstant(value, is_active, V(0)) && is_active) {
          blocks[b].is_tile = true;
          blocks[b].tile_value = value;
        } else {
          blocks[b].leaf = leaf.release();
        }
      }
    });
    auto& tree = into.tree();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (blocks[b].leaf) {
        tree.addLeaf(blocks[b].leaf);
      } else if (blocks[b].is_tile) {
        const int x0 = static_cast<int>(b % static_cast<std::size_t>(columns)) * dim;
        const int y0 = static_cast<int>(b / static_cast<std::size_t>(columns)) * dim;
        tree.addTile(1, openvdb::Coord(x0, y0, k0), blocks[b].tile_value, true);
      }
    }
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
  impl_->geometry = geometry;
  impl_->kind = kind;
  impl_->type = type;
  impl_->grid = with_grid_type(type, [](auto tag) -> openvdb::GridBase::Ptr {
    using GridT = typename decltype(tag)::type;
    return GridT::create(typename GridT::ValueType(0));
  });
  impl_->is_added.assign(static_cast<std::size_t>((geometry.size[2] + slab_depth - 1) / slab_depth), false);
  VdbAccess::transform_of(geometry);  // a singular geometry fails here, before any reading
}

VolumeBuilder::VolumeBuilder(const GridGeometry& geometry, VolumeKind kind)
    : VolumeBuilder(geometry, kind, kind == VolumeKind::labels ? ValueType::int32 : ValueType::float32) {}

VolumeBuilder::~VolumeBuilder() = default;

VolumeKind VolumeBuilder::kind() const { return impl_->kind; }
ValueType VolumeBuilder::value_type() const { return impl_->type; }
const GridGeometry& VolumeBuilder::geometry() const { return impl_->geometry; }

void VolumeBuilder::add_slab(int k0, int depth, const float* values) {
  if (impl_->kind != VolumeKind::image) throw std::logic_error("VolumeBuilder: float slab for a labels volume");
  impl_->check_slab(k0, depth);
  if (impl_->type != ValueType::float32) {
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
    if (!is_whole || !holds(impl_->type, lo) || !holds(impl_->type, hi))
      impl_->convert_to(wider_type(impl_->type, lo, hi, is_whole));
  }
  impl_->with_typed_grid([&](auto& typed) { impl_->add(typed, k0, depth, values); });
}

void VolumeBuilder::add_slab(int k0, int depth, const std::int32_t* values) {
  if (impl_->kind != VolumeKind::labels) throw std::logic_error("VolumeBuilder: int32 slab for an image volume");
  impl_->check_slab(k0, depth);
  impl_->add(*openvdb::GridBase::grid<openvdb::Int32Grid>(impl_->grid), k0, depth, values);
}

void VolumeBuilder::make_image(ValueType type) {
  if (impl_->kind == VolumeKind::image) return;
  if (type == ValueType::int32) throw std::logic_error("VolumeBuilder: an int32 image");
  // The labels so far must fit `type`; a value that does not widens it as a slab would.
  const auto range = openvdb::tools::minMax(openvdb::GridBase::grid<openvdb::Int32Grid>(impl_->grid)->tree());
  const double low = std::min(0.0, static_cast<double>(range.min())),
               high = std::max(0.0, static_cast<double>(range.max()));
  if (!holds(type, low) || !holds(type, high)) type = wider_type(type, low, high, /*is_whole=*/true);
  impl_->convert_to(type);
  impl_->kind = VolumeKind::image;
}

void VolumeBuilder::fill_slices(int k0, int k1, double value) {
  const GridGeometry& g = impl_->geometry;
  if (k1 <= k0 || value == 0 || g.size[0] <= 0 || g.size[1] <= 0) return;
  if (impl_->kind == VolumeKind::image && !holds(impl_->type, value))
    impl_->convert_to(wider_type(impl_->type, std::min(value, 0.0), std::max(value, 0.0), value == std::floor(value)));
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, k0), openvdb::Coord(g.size[0] - 1, g.size[1] - 1, k1 - 1));
  impl_->with_typed_grid([&](auto& grid) {
    using V = typename std::decay_t<decltype(grid)>::ValueType;
    grid.tree().fill(box, static_cast<V>(value), true);
  });
}

Volume VolumeBuilder::finish(std::map<std::string, std::string> metadata) {
  // As from_dense: uniform tiles merged into larger ones where a whole node is one value.
  impl_->with_typed_grid([](auto& grid) {
    using V = typename std::decay_t<decltype(grid)>::ValueType;
    openvdb::tools::pruneTiles(grid.tree(), V(0));
  });
  Volume volume = VdbAccess::make(impl_->grid, impl_->geometry, std::move(metadata));
  impl_->grid.reset();
  return volume;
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
