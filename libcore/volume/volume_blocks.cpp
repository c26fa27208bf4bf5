#include "libcore/volume/volume_blocks.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include "libcore/volume/vdb_access.h"

namespace core {

namespace {

void grow(IndexBox& box, const IndexBox& other) {
  if (other.is_empty()) return;
  if (box.is_empty()) {
    box = other;
    return;
  }
  for (std::size_t a = 0; a < 3; ++a) {
    box.first[a] = std::min(box.first[a], other.first[a]);
    box.last[a] = std::max(box.last[a], other.last[a]);
  }
}

// The box of the selected voxels of one leaf (8^3 values, z fastest), in leaf-local coordinates.
template <class T, class Select>
IndexBox leaf_bounds(const T* values, Select&& is_selected) {
  IndexBox box;
  for (int n = 0; n < 512; ++n) {
    if (!is_selected(values[n])) continue;
    const int x = n >> 6, y = (n >> 3) & 7, z = n & 7;
    grow(box, IndexBox{{x, y, z}, {x, y, z}});
  }
  return box;
}

template <class GridT, class Select>
IndexBox bounds_of(const GridT& grid, const GridGeometry& geometry, Select is_selected, int threads) {
  using LeafT = typename GridT::TreeType::LeafNodeType;
  std::vector<const LeafT*> leaves;
  grid.tree().getNodes(leaves);

  // Leaves in chunks handed out dynamically; per-thread boxes merged at the end (a union does not
  // depend on the order).
  const int workers = std::max(1, std::min(threads, static_cast<int>(leaves.size() / 256) + 1));
  std::vector<IndexBox> found(static_cast<std::size_t>(workers));
  std::atomic<std::size_t> next{0};
  auto work = [&](int worker) {
    IndexBox& box = found[static_cast<std::size_t>(worker)];
    constexpr std::size_t chunk = 64;
    for (std::size_t begin = next.fetch_add(chunk); begin < leaves.size(); begin = next.fetch_add(chunk)) {
      for (std::size_t n = begin; n < std::min(leaves.size(), begin + chunk); ++n) {
        const LeafT& leaf = *leaves[n];
        IndexBox local = leaf_bounds(leaf.buffer().data(), is_selected);
        if (local.is_empty()) continue;
        const openvdb::Coord origin = leaf.origin();
        for (std::size_t a = 0; a < 3; ++a) {
          local.first[a] += origin[static_cast<int>(a)];
          local.last[a] += origin[static_cast<int>(a)];
        }
        grow(box, local.clipped(geometry));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();

  IndexBox box;
  for (const auto& b : found) grow(box, b);
  // Tiles (constant blocks above the leaf level), active or not.
  auto tile = grid.tree().cbeginValueAll();
  tile.setMaxDepth(GridT::TreeType::ValueAllCIter::LEAF_DEPTH - 1);
  for (; tile; ++tile) {
    if (!is_selected(*tile)) continue;
    openvdb::CoordBBox bbox;
    tile.getBoundingBox(bbox);
    grow(box,
         IndexBox{{bbox.min().x(), bbox.min().y(), bbox.min().z()}, {bbox.max().x(), bbox.max().y(), bbox.max().z()}}
             .clipped(geometry));
  }
  return box;
}

// Leaf blocks are 8^3, stored z fastest: offset = x << 6 | y << 3 | z.
template <class GridT, class Select>
void read_blocks(const GridT& grid, const IndexBox& box, Select is_selected, std::uint8_t* inside, float* values) {
  using ValueT = typename GridT::ValueType;
  const std::size_t nx = static_cast<std::size_t>(box.size(0)), ny = static_cast<std::size_t>(box.size(1));
  const ValueT background = grid.background();
  std::memset(inside, is_selected(background) ? 1 : 0, box.voxel_count());
  if (values) std::fill(values, values + box.voxel_count(), static_cast<float>(background));
  auto at = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k - box.first[2]) * ny + static_cast<std::size_t>(j - box.first[1])) * nx +
           static_cast<std::size_t>(i - box.first[0]);
  };
  auto floor8 = [](int v) { return v & ~7; };
  auto accessor = grid.getConstAccessor();
  for (int bz = floor8(box.first[2]); bz <= box.last[2]; bz += 8) {
    const int z0 = std::max(bz, box.first[2]), z1 = std::min(bz + 7, box.last[2]);
    for (int by = floor8(box.first[1]); by <= box.last[1]; by += 8) {
      const int y0 = std::max(by, box.first[1]), y1 = std::min(by + 7, box.last[1]);
      for (int bx = floor8(box.first[0]); bx <= box.last[0]; bx += 8) {
        const int x0 = std::max(bx, box.first[0]), x1 = std::min(bx + 7, box.last[0]);
        const openvdb::Coord origin(bx, by, bz);
        if (const auto* leaf = accessor.probeConstLeaf(origin)) {
          const ValueT* data = leaf->buffer().data();
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y) {
              const std::size_t first = at(x0, y, z);
              const int base = ((y - by) << 3) | (z - bz);
              for (int x = x0; x <= x1; ++x) {
                const ValueT v = data[((x - bx) << 6) | base];
                inside[first + static_cast<std::size_t>(x - x0)] = is_selected(v) ? 1 : 0;
                if (values) values[first + static_cast<std::size_t>(x - x0)] = static_cast<float>(v);
              }
            }
          continue;
        }
        const ValueT v = accessor.getValue(origin);  // the whole block: a tile, or background
        if (v == background) continue;
        const std::uint8_t flag = is_selected(v) ? 1 : 0;
        for (int z = z0; z <= z1; ++z)
          for (int y = y0; y <= y1; ++y) {
            const std::size_t first = at(x0, y, z);
            std::memset(inside + first, flag, static_cast<std::size_t>(x1 - x0 + 1));
            if (values)
              std::fill(values + first, values + first + static_cast<std::size_t>(x1 - x0 + 1), static_cast<float>(v));
          }
      }
    }
  }
}

}  // namespace

IndexBox selected_bounds(const Volume& volume, const VoxelSelection& selection, int threads) {
  const GridGeometry& geometry = volume.geometry();
  const IndexBox extent = extent_box(geometry);
  if (extent.is_empty()) return {};
  if (selection.contains(0.0)) return extent;
  const auto grid = VdbAccess::grid(volume);
  if (volume.kind() == VolumeKind::labels) {
    const auto labels = openvdb::gridConstPtrCast<openvdb::Int32Grid>(grid);
    if (selection.label) {
      const std::int32_t label = *selection.label;
      return bounds_of(
          *labels, geometry, [label](std::int32_t v) { return v == label; }, threads);
    }
    const double iso = selection.iso;
    return bounds_of(
        *labels, geometry, [iso](std::int32_t v) { return static_cast<double>(v) >= iso; }, threads);
  }
  return with_grid(volume, [&](const auto& image) {
    return bounds_of(
        image, geometry, [selection](auto v) { return selection.contains(static_cast<double>(v)); }, threads);
  });
}

void read_box(const Volume& volume, const IndexBox& box, const VoxelSelection& selection, std::uint8_t* inside,
              float* values) {
  if (box.is_empty()) return;
  const auto grid = VdbAccess::grid(volume);
  if (volume.kind() == VolumeKind::labels) {
    const auto& labels = *openvdb::gridConstPtrCast<openvdb::Int32Grid>(grid);
    if (selection.label) {
      const std::int32_t label = *selection.label;
      read_blocks(
          labels, box, [label](std::int32_t v) { return v == label; }, inside, values);
    } else {
      const double iso = selection.iso;
      read_blocks(
          labels, box, [iso](std::int32_t v) { return static_cast<double>(v) >= iso; }, inside, values);
    }
  } else {
    with_grid(volume, [&](const auto& image) {
      read_blocks(
          image, box, [selection](auto v) { return selection.contains(static_cast<double>(v)); }, inside, values);
    });
  }
  // Voxels outside the extent are 0, whatever a foreign file may store there.
  const GridGeometry& g = volume.geometry();
  if (box.clipped(g) == box) return;
  const IndexBox extent = extent_box(g);
  const std::uint8_t outside_flag = selection.contains(0.0) ? 1 : 0;
  const std::size_t nx = static_cast<std::size_t>(box.size(0));
  std::size_t p = 0;
  for (int k = box.first[2]; k <= box.last[2]; ++k)
    for (int j = box.first[1]; j <= box.last[1]; ++j, p += nx) {
      const bool is_outside = k < 0 || k > extent.last[2] || j < 0 || j > extent.last[1];
      for (int i = box.first[0]; i <= box.last[0]; ++i) {
        if (!is_outside && i >= 0 && i <= extent.last[0]) continue;
        const std::size_t q = p + static_cast<std::size_t>(i - box.first[0]);
        inside[q] = outside_flag;
        if (values) values[q] = 0.0f;
      }
    }
}

}  // namespace core
