#include "libcore/volume/volume_builder.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/vdb_access.h"

namespace core {

struct VolumeBuilder::Impl {
  GridGeometry geometry;
  VolumeKind kind = VolumeKind::image;
  openvdb::FloatGrid::Ptr image;
  openvdb::Int32Grid::Ptr labels;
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

  // Leaves are made on every core, then inserted in a fixed order: the tree is the same on any number
  // of threads. As copyFromDense does (with tolerance 0): voxels equal to 0 are not stored, and a
  // leaf whose voxels all hold one value becomes a tile. Done here rather than by copyFromDense,
  // whose registered ValueAccessor trips UBSan inside TBB's hash map (a marker pointer cast) in the
  // sanitized fuzz builds.
  template <class GridT, class T>
  void add(GridT& grid, int k0, int depth, const T* values) {
    check_slab(k0, depth);
    using LeafT = typename GridT::TreeType::LeafNodeType;
    const int nx = geometry.size[0], ny = geometry.size[1];
    const int dim = static_cast<int>(LeafT::DIM);
    const int columns = (nx + dim - 1) / dim, rows = (ny + dim - 1) / dim;
    struct Block {
      LeafT* leaf = nullptr;
      bool is_tile = false;
      T tile_value{};
    };
    std::vector<Block> blocks(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        const int x0 = static_cast<int>(b % static_cast<std::size_t>(columns)) * dim;
        const int y0 = static_cast<int>(b / static_cast<std::size_t>(columns)) * dim;
        auto leaf = std::make_unique<LeafT>(openvdb::Coord(x0, y0, k0), T(0), false);
        bool is_stored = false;
        for (int z = 0; z < depth; ++z)
          for (int y = 0; y < std::min(dim, ny - y0); ++y) {
            const T* row = values + static_cast<std::size_t>(x0) +
                           static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y0 + y) +
                                                           static_cast<std::size_t>(ny) * static_cast<std::size_t>(z));
            for (int x = 0; x < std::min(dim, nx - x0); ++x)
              if (row[x] != T(0)) {
                leaf->setValueOn(LeafT::coordToOffset(openvdb::Coord(x, y, z)), row[x]);
                is_stored = true;
              }
          }
        if (!is_stored) continue;
        T value{};
        bool is_active = false;
        if (leaf->isConstant(value, is_active, T(0)) && is_active) {
          blocks[b].is_tile = true;
          blocks[b].tile_value = value;
        } else {
          blocks[b].leaf = leaf.release();
        }
      }
    });
    auto& tree = grid.tree();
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

VolumeBuilder::VolumeBuilder(const GridGeometry& geometry, VolumeKind kind) : impl_(std::make_unique<Impl>()) {
  ensure_openvdb();
  for (int a = 0; a < 3; ++a)
    if (geometry.size[static_cast<std::size_t>(a)] < 0) throw InputError("volume has a negative size");
  impl_->geometry = geometry;
  impl_->kind = kind;
  if (kind == VolumeKind::image) {
    impl_->image = openvdb::FloatGrid::create(0.0f);
  } else {
    impl_->labels = openvdb::Int32Grid::create(0);
  }
  impl_->is_added.assign(static_cast<std::size_t>((geometry.size[2] + slab_depth - 1) / slab_depth), false);
  VdbAccess::transform_of(geometry);  // a singular geometry fails here, before any reading
}

VolumeBuilder::~VolumeBuilder() = default;

VolumeKind VolumeBuilder::kind() const { return impl_->kind; }
const GridGeometry& VolumeBuilder::geometry() const { return impl_->geometry; }

void VolumeBuilder::add_slab(int k0, int depth, const float* values) {
  if (impl_->kind != VolumeKind::image) throw std::logic_error("VolumeBuilder: float slab for a labels volume");
  impl_->add(*impl_->image, k0, depth, values);
}

void VolumeBuilder::add_slab(int k0, int depth, const std::int32_t* values) {
  if (impl_->kind != VolumeKind::labels) throw std::logic_error("VolumeBuilder: int32 slab for an image volume");
  impl_->add(*impl_->labels, k0, depth, values);
}

void VolumeBuilder::make_image() {
  if (impl_->kind == VolumeKind::image) return;
  auto image = openvdb::FloatGrid::create(0.0f);
  openvdb::Int32Tree& from = impl_->labels->tree();
  openvdb::FloatTree& to = image->tree();
  // Take the leaves out first, so that each is freed as soon as its float copy exists.
  std::vector<openvdb::Int32Tree::LeafNodeType*> leaves;
  leaves.reserve(from.leafCount());
  from.stealNodes(leaves);
  for (openvdb::Int32Tree::LeafNodeType* leaf : leaves) {
    auto* copy = new openvdb::FloatTree::LeafNodeType(leaf->origin(), 0.0f);
    for (openvdb::Index n = 0; n < openvdb::Int32Tree::LeafNodeType::SIZE; ++n)
      copy->setValueOnly(n, static_cast<float>(leaf->getValue(n)));
    copy->setValueMask(leaf->getValueMask());
    to.addLeaf(copy);
    delete leaf;
  }
  for (auto tile = from.cbeginValueOn(); tile; ++tile)  // only tiles are left
    to.addTile(static_cast<openvdb::Index>(tile.getLevel()), tile.getCoord(), static_cast<float>(*tile), true);
  impl_->labels.reset();
  impl_->image = image;
  impl_->kind = VolumeKind::image;
}

void VolumeBuilder::fill_slices(int k0, int k1, double value) {
  const GridGeometry& g = impl_->geometry;
  if (k1 <= k0 || value == 0 || g.size[0] <= 0 || g.size[1] <= 0) return;
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, k0), openvdb::Coord(g.size[0] - 1, g.size[1] - 1, k1 - 1));
  if (impl_->kind == VolumeKind::image) {
    impl_->image->tree().fill(box, static_cast<float>(value), true);
  } else {
    impl_->labels->tree().fill(box, static_cast<std::int32_t>(value), true);
  }
}

Volume VolumeBuilder::finish(std::map<std::string, std::string> metadata) {
  // As from_dense: uniform tiles merged into larger ones where a whole node is one value.
  if (impl_->image) openvdb::tools::pruneTiles(impl_->image->tree(), 0.0f);
  if (impl_->labels) openvdb::tools::pruneTiles(impl_->labels->tree(), 0);
  openvdb::GridBase::Ptr grid =
      impl_->kind == VolumeKind::image ? openvdb::GridBase::Ptr(impl_->image) : openvdb::GridBase::Ptr(impl_->labels);
  Volume volume = VdbAccess::make(grid, impl_->geometry, std::move(metadata));
  impl_->image.reset();
  impl_->labels.reset();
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

}  // namespace core
