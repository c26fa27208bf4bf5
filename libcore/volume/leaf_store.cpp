#include "libcore/volume/leaf_store.h"

#include <openvdb/tools/Prune.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "libcore/volume/vdb_access.h"

namespace core {

namespace {

template <class GridT>
using RegionNode = typename GridT::TreeType::RootNodeType::ChildNodeType::ChildNodeType;
template <class GridT>
using TopNode = typename GridT::TreeType::RootNodeType::ChildNodeType;

static_assert(RegionNode<openvdb::FloatGrid>::DIM == LeafStore::region_dim, "5-4-3 trees");
static_assert(TopNode<openvdb::FloatGrid>::DIM == LeafStore::top_dim, "5-4-3 trees");

constexpr int leaf_dim = 8;
constexpr std::size_t leaf_size = 512;

// OpenVDB's file order of level-1 nodes: by top-level node (the root's table is ordered by x, y,
// z), then by offset inside it (x slowest, z fastest).
auto file_order_key(const openvdb::Coord& c) {
  return std::make_tuple(c.x() / LeafStore::top_dim, c.y() / LeafStore::top_dim, c.z() / LeafStore::top_dim, c.x(),
                         c.y(), c.z());
}

openvdb::CoordBBox region_box(const openvdb::Coord& origin) {
  return openvdb::CoordBBox::createCube(origin, LeafStore::region_dim);
}

}  // namespace

LeafStore::LeafStore(const GridGeometry& geometry, ValueType type) : geometry_(geometry), type_(type) {
  slabs_.resize(static_cast<std::size_t>(std::max(0, (geometry.size[2] + leaf_dim - 1) / leaf_dim)));
}

// As VolumeBuilder did with OpenVDB leaves: each block is first made as a leaf (to ask OpenVDB's own
// isConstant, NaN and all, whether it is a tile), then the leaves are copied into one allocation.
template <class V, class T>
void LeafStore::add(int k0, int depth, const T* values) {
  using LeafT = typename openvdb::tree::Tree4<V, 5, 4, 3>::Type::LeafNodeType;
  const int nx = geometry_.size[0], ny = geometry_.size[1];
  const std::size_t block_count = static_cast<std::size_t>(columns()) * static_cast<std::size_t>(rows());
  Slab& slab = slabs_[static_cast<std::size_t>(k0 / leaf_dim)];
  slab = Slab{};
  slab.blocks.assign(block_count, -1);
  std::vector<V> tile_values(block_count, V(0));
  // Voxel (x, y, z) of block b at leaf offset n: calls f(n, value) for its values other than 0.
  auto for_each_value = [&](std::size_t b, auto&& f) {
    const int x0 = static_cast<int>(b % static_cast<std::size_t>(columns())) * leaf_dim;
    const int y0 = static_cast<int>(b / static_cast<std::size_t>(columns())) * leaf_dim;
    for (int z = 0; z < depth; ++z)
      for (int y = 0; y < std::min(leaf_dim, ny - y0); ++y) {
        const T* row = values + static_cast<std::size_t>(x0) +
                       static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y0 + y) +
                                                       static_cast<std::size_t>(ny) * static_cast<std::size_t>(z));
        for (int x = 0; x < std::min(leaf_dim, nx - x0); ++x)
          if (row[x] != T(0)) f(LeafT::coordToOffset(openvdb::Coord(x, y, z)), static_cast<V>(row[x]));
      }
  };
  constexpr std::int32_t is_leaf = 0, is_tile = -2;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, block_count), [&](const tbb::blocked_range<std::size_t>& r) {
    LeafT leaf(openvdb::Coord(0, 0, 0), V(0), false);
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      leaf.fill(V(0), false);
      bool is_stored = false;
      for_each_value(b, [&](openvdb::Index n, V v) {
        leaf.setValueOn(n, v);
        is_stored = true;
      });
      if (!is_stored) continue;
      V value{};
      bool is_active = false;
      if (leaf.isConstant(value, is_active, V(0)) && is_active) {
        slab.blocks[b] = is_tile;
        tile_values[b] = value;
      } else {
        slab.blocks[b] = is_leaf;
      }
    }
  });
  std::vector<std::size_t> leaf_blocks;
  for (std::size_t b = 0; b < block_count; ++b) {
    if (slab.blocks[b] == is_leaf) {
      slab.blocks[b] = static_cast<std::int32_t>(leaf_blocks.size());
      leaf_blocks.push_back(b);
    } else if (slab.blocks[b] == is_tile) {
      slab.blocks[b] = -2 - static_cast<std::int32_t>(slab.tiles.size());
      slab.tiles.push_back(static_cast<double>(tile_values[b]));
    }
  }
  slab.leaf_count = leaf_blocks.size();
  if (slab.leaf_count == 0) return;
  slab.values.reset(new unsigned char[slab.leaf_count * leaf_size * sizeof(V)]);
  V* into = reinterpret_cast<V*>(slab.values.get());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaf_blocks.size()),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t l = r.begin(); l != r.end(); ++l) {
                        V* leaf = into + l * leaf_size;
                        std::fill(leaf, leaf + leaf_size, V(0));
                        for_each_value(leaf_blocks[l], [&](openvdb::Index n, V v) { leaf[n] = v; });
                      }
                    });
}

void LeafStore::add_slab(int k0, int depth, const float* values) {
  with_grid_type(type_, [&](auto tag) { add<typename decltype(tag)::type::ValueType>(k0, depth, values); });
}

void LeafStore::add_slab(int k0, int depth, const std::int32_t* values) {
  with_grid_type(type_, [&](auto tag) { add<typename decltype(tag)::type::ValueType>(k0, depth, values); });
}

void LeafStore::fill(const openvdb::CoordBBox& box, double value) { fills_.push_back({box, value}); }

void LeafStore::convert_to(ValueType to) {
  if (to == type_) return;
  with_grid_type(type_, [&](auto from_tag) {
    using From = typename decltype(from_tag)::type::ValueType;
    with_grid_type(to, [&](auto to_tag) {
      using To = typename decltype(to_tag)::type::ValueType;
      for (Slab& slab : slabs_) {
        if (slab.leaf_count == 0) continue;
        const std::size_t n = slab.leaf_count * leaf_size;
        std::unique_ptr<unsigned char[]> converted(new unsigned char[n * sizeof(To)]);
        const From* from = reinterpret_cast<const From*>(slab.values.get());
        To* into = reinterpret_cast<To*>(converted.get());
        for (std::size_t i = 0; i < n; ++i) into[i] = static_cast<To>(from[i]);
        slab.values = std::move(converted);
      }
    });
  });
  type_ = to;
}

ValueRange LeafStore::value_range() const {
  ValueRange range;
  with_grid_type(type_, [&](auto tag) {
    using V = typename decltype(tag)::type::ValueType;
    for (const Slab& slab : slabs_) {
      const V* values = reinterpret_cast<const V*>(slab.values.get());
      for (std::size_t i = 0; i < slab.leaf_count * leaf_size; ++i) {
        range.min = std::min(range.min, static_cast<double>(values[i]));
        range.max = std::max(range.max, static_cast<double>(values[i]));
      }
      for (double t : slab.tiles) range.min = std::min(range.min, t), range.max = std::max(range.max, t);
    }
  });
  for (const Fill& f : fills_) range.min = std::min(range.min, f.value), range.max = std::max(range.max, f.value);
  return range;
}

template <class GridT>
void LeafStore::add_blocks(GridT& into, std::size_t s, const openvdb::CoordBBox& box) const {
  using LeafT = typename GridT::TreeType::LeafNodeType;
  using V = typename GridT::ValueType;
  const Slab& slab = slabs_[s];
  if (slab.blocks.empty()) return;
  const int k0 = static_cast<int>(s) * leaf_dim;
  const V* values = reinterpret_cast<const V*>(slab.values.get());
  auto& tree = into.tree();
  const int bx0 = std::max(0, box.min().x() / leaf_dim), bx1 = std::min(columns() - 1, box.max().x() / leaf_dim);
  const int by0 = std::max(0, box.min().y() / leaf_dim), by1 = std::min(rows() - 1, box.max().y() / leaf_dim);
  for (int by = by0; by <= by1; ++by)
    for (int bx = bx0; bx <= bx1; ++bx) {
      const std::int32_t code = slab.blocks[static_cast<std::size_t>(by) * static_cast<std::size_t>(columns()) +
                                            static_cast<std::size_t>(bx)];
      const openvdb::Coord origin(bx * leaf_dim, by * leaf_dim, k0);
      if (code >= 0) {
        auto* leaf = new LeafT(origin, V(0), false);
        const V* from = values + static_cast<std::size_t>(code) * leaf_size;
        std::copy(from, from + leaf_size, leaf->buffer().data());
        typename LeafT::NodeMaskType mask;
        for (openvdb::Index n = 0; n < leaf_size; ++n)
          if (from[n] != V(0)) mask.setOn(n);
        leaf->setValueMask(mask);
        tree.addLeaf(leaf);
      } else if (code <= -2) {
        tree.addTile(1, origin, static_cast<V>(slab.tiles[static_cast<std::size_t>(-2 - code)]), true);
      }
    }
}

template <class GridT>
void LeafStore::add_fills(GridT& into, const openvdb::CoordBBox& box) const {
  using V = typename GridT::ValueType;
  for (const Fill& f : fills_) {
    openvdb::CoordBBox clipped = f.box;
    clipped.intersect(box);
    if (clipped.hasVolume()) into.tree().fill(clipped, static_cast<V>(f.value), true);
  }
}

openvdb::GridBase::Ptr LeafStore::take_grid() {
  return with_grid_type(type_, [&](auto tag) -> openvdb::GridBase::Ptr {
    using GridT = typename decltype(tag)::type;
    auto grid = GridT::create(typename GridT::ValueType(0));
    const openvdb::CoordBBox all(openvdb::Coord(0), openvdb::Coord(std::numeric_limits<int>::max() - 1));
    for (std::size_t s = 0; s < slabs_.size(); ++s) {
      add_blocks(*grid, s, all);
      slabs_[s] = Slab{};  // its values are leaves now
    }
    add_fills(*grid, all);
    fills_.clear();
    openvdb::tools::pruneTiles(grid->tree(), typename GridT::ValueType(0));
    return grid;
  });
}

std::vector<openvdb::Coord> LeafStore::regions() const {
  std::vector<openvdb::Coord> origins;
  auto region_of = [](int x, int y, int z) {
    return openvdb::Coord(x & ~(region_dim - 1), y & ~(region_dim - 1), z & ~(region_dim - 1));
  };
  for (std::size_t s = 0; s < slabs_.size(); ++s)
    for (std::size_t b = 0; b < slabs_[s].blocks.size(); ++b)
      if (slabs_[s].blocks[b] != -1)
        origins.push_back(region_of(static_cast<int>(b % static_cast<std::size_t>(columns())) * leaf_dim,
                                    static_cast<int>(b / static_cast<std::size_t>(columns())) * leaf_dim,
                                    static_cast<int>(s) * leaf_dim));
  for (const Fill& f : fills_) {
    if (!f.box.hasVolume()) continue;
    for (int x = f.box.min().x() & ~(region_dim - 1); x <= f.box.max().x(); x += region_dim)
      for (int y = f.box.min().y() & ~(region_dim - 1); y <= f.box.max().y(); y += region_dim)
        for (int z = f.box.min().z() & ~(region_dim - 1); z <= f.box.max().z(); z += region_dim)
          origins.push_back(openvdb::Coord(x, y, z));
  }
  std::sort(origins.begin(), origins.end(),
            [](const openvdb::Coord& a, const openvdb::Coord& b) { return file_order_key(a) < file_order_key(b); });
  origins.erase(std::unique(origins.begin(), origins.end()), origins.end());
  return origins;
}

void LeafStore::build_region(openvdb::GridBase& into, const openvdb::Coord& origin) const {
  with_grid_type(type_, [&](auto tag) {
    using GridT = typename decltype(tag)::type;
    if (!into.isType<GridT>()) throw std::logic_error("LeafStore::build_region: a grid of another type");
    auto& grid = static_cast<GridT&>(into);
    const openvdb::CoordBBox box = region_box(origin);
    const std::size_t s0 = static_cast<std::size_t>(origin.z() / leaf_dim);
    const std::size_t s1 = std::min(slabs_.size(), s0 + region_dim / leaf_dim);
    for (std::size_t s = s0; s < s1; ++s) add_blocks(grid, s, box);
    add_fills(grid, box);
    openvdb::tools::pruneTiles(grid.tree(), typename GridT::ValueType(0));
  });
}

template <class GridT>
LeafStore::Summary LeafStore::summarise() const {
  using TreeT = typename GridT::TreeType;
  using Top = TopNode<GridT>;
  using Node = RegionNode<GridT>;
  Summary summary;
  const openvdb::Index64 empty_tree = TreeT().memUsage();
  summary.memory_bytes = empty_tree;
  typename Top::NodeMaskType top_mask;
  const openvdb::Index64 top_node =
      Top::NUM_VALUES * sizeof(typename Top::UnionType) + 2 * top_mask.memUsage() + sizeof(openvdb::Coord);
  std::optional<openvdb::Coord> last_top;
  for (const openvdb::Coord& origin : regions()) {
    GridT grid(typename GridT::ValueType(0));
    build_region(grid, origin);
    const TreeT& tree = grid.tree();
    summary.active_voxels += tree.activeVoxelCount();
    openvdb::CoordBBox box;
    if (tree.evalActiveVoxelBoundingBox(box)) summary.bbox.expand(box);
    // Each region's tree has its own root and top-level node: count them once.
    const openvdb::Coord top = origin & ~(top_dim - 1);
    summary.memory_bytes += tree.memUsage() - empty_tree - (last_top == top ? top_node : 0);
    last_top = top;
    const Top* top_node_of_region = tree.template probeConstNode<Top>(origin);
    if (!top_node_of_region) throw std::logic_error("LeafStore: a region without its top-level node");
    Region region;
    region.origin = origin;
    region.is_node = tree.template probeConstNode<Node>(origin) != nullptr;
    if (!region.is_node) {
      const openvdb::Index n = Top::coordToOffset(origin);
      region.tile = static_cast<double>(top_node_of_region->getTable()[n].getValue());
      region.is_active_tile = top_node_of_region->getValueMask().isOn(n);
    }
    summary.regions.push_back(region);
  }
  return summary;
}

const LeafStore::Summary& LeafStore::summary() const {
  std::call_once(summarised_, [&] {
    summary_ = with_grid_type(type_, [&](auto tag) { return summarise<typename decltype(tag)::type>(); });
  });
  return summary_;
}

std::size_t LeafStore::held_bytes() const {
  std::size_t bytes = sizeof(*this) + slabs_.capacity() * sizeof(Slab) + fills_.capacity() * sizeof(Fill);
  for (const Slab& slab : slabs_)
    bytes += slab.blocks.capacity() * sizeof(std::int32_t) + slab.tiles.capacity() * sizeof(double) +
             slab.leaf_count * leaf_size * size_of(type_);
  return bytes + summary_.regions.capacity() * sizeof(Region);
}

}  // namespace core
