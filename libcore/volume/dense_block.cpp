#include "libcore/volume/dense_block.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Prune.h>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "libcore/volume/vdb_access.h"
#include "libcore/volume/volume_builder.h"

namespace core {

namespace {

openvdb::CoordBBox bbox_of(const IndexBox& box) {
  return {openvdb::Coord(box.first[0], box.first[1], box.first[2]),
          openvdb::Coord(box.last[0], box.last[1], box.last[2])};
}

// Fills `block` (whose values hold box.voxel_count() values) with the grid's values over block.box.
template <class GridT, class T>
void fill_block(const GridT& grid, DenseBlock<T>& block) {
  if (block.box.is_empty()) return;
  // DenseBlock stores i fastest: OpenVDB's LayoutXYZ. copyToDense writes every voxel of the box, and
  // the grid holds nothing outside the extent, so the part of the box beyond it reads as background.
  openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(bbox_of(block.box), block.values.data());
  openvdb::tools::copyToDense(grid, dense, /*serial=*/true);
}

template <class GridT, class T>
DenseBlock<T> read_block(const GridT& grid, const IndexBox& box) {
  DenseBlock<T> block;
  block.box = box;
  block.values.resize(box.voxel_count());
  fill_block(grid, block);
  return block;
}

template <class GridT, class T>
void slabs(const GridT& grid, const IndexBox& box, int depth, const std::function<void(const DenseBlock<T>&)>& use) {
  if (box.is_empty()) return;
  DenseBlock<T> slab;
  for (int k = box.first[2]; k <= box.last[2]; k += depth) {
    slab.box = box;
    slab.box.first[2] = k;
    slab.box.last[2] = std::min(box.last[2], k + depth - 1);
    slab.values.resize(slab.box.voxel_count());
    fill_block(grid, slab);
    use(slab);
  }
}

// The values of `block` inside `inner` (a sub-box of block.box) as a block of their own.
template <class T>
DenseBlock<T> sub_block(const DenseBlock<T>& block, const IndexBox& inner) {
  DenseBlock<T> out;
  out.box = inner;
  out.values.resize(inner.voxel_count());
  std::size_t n = 0;
  for (int k = inner.first[2]; k <= inner.last[2]; ++k)
    for (int j = inner.first[1]; j <= inner.last[1]; ++j) {
      const std::size_t from = block.at(inner.first[0], j, k);
      std::copy(block.values.begin() + static_cast<std::ptrdiff_t>(from),
                block.values.begin() + static_cast<std::ptrdiff_t>(from) + inner.size(0),
                out.values.begin() + static_cast<std::ptrdiff_t>(n));
      n += static_cast<std::size_t>(inner.size(0));
    }
  return out;
}

template <class GridT, class T>
Volume volume_from(const DenseBlock<T>& block, const GridGeometry& geometry,
                   std::map<std::string, std::string> metadata) {
  ensure_openvdb();
  auto grid = GridT::create(T(0));
  const IndexBox inside = block.box.clipped(geometry);
  if (!inside.is_empty()) {
    const DenseBlock<T> clipped = inside == block.box ? DenseBlock<T>{} : sub_block(block, inside);
    const DenseBlock<T>& source = inside == block.box ? block : clipped;
    openvdb::tools::Dense<T, openvdb::tools::LayoutXYZ> dense(bbox_of(inside), const_cast<T*>(source.values.data()));
    // Tolerance 0: exactly the zeros are left out (copyFromDense only reads the dense array).
    openvdb::tools::copyFromDense(dense, *grid, T(0));
  }
  return VdbAccess::make(grid, geometry, std::move(metadata));
}

}  // namespace

IndexBox IndexBox::grown(const std::array<int, 3>& margin) const {
  if (is_empty()) return *this;
  IndexBox out = *this;
  for (std::size_t a = 0; a < 3; ++a) {
    out.first[a] -= margin[a];
    out.last[a] += margin[a];
  }
  return out;
}

IndexBox IndexBox::clipped(const GridGeometry& geometry) const {
  IndexBox out;
  for (std::size_t a = 0; a < 3; ++a) {
    out.first[a] = std::max(first[a], 0);
    out.last[a] = std::min(last[a], geometry.size[a] - 1);
  }
  return out.is_empty() ? IndexBox{} : out;
}

IndexBox extent_box(const GridGeometry& geometry) {
  IndexBox box{{0, 0, 0}, {geometry.size[0] - 1, geometry.size[1] - 1, geometry.size[2] - 1}};
  return box.is_empty() ? IndexBox{} : box;
}

IndexBox stored_bounds(const Volume& volume) {
  const auto grid = VdbAccess::grid(volume);
  if (grid->activeVoxelCount() == 0) return {};
  const openvdb::CoordBBox b = grid->evalActiveVoxelBoundingBox();
  return {{b.min().x(), b.min().y(), b.min().z()}, {b.max().x(), b.max().y(), b.max().z()}};
}

void for_each_slab(const Volume& volume, const IndexBox& box, int depth,
                   const std::function<void(const DenseBlock<float>&)>& use) {
  if (volume.kind() != VolumeKind::image) throw std::logic_error("image slabs of a labels volume");
  with_grid(volume, [&](const auto& grid) { slabs(grid, box, std::max(1, depth), use); });
}

void for_each_slab(const Volume& volume, const IndexBox& box, int depth,
                   const std::function<void(const DenseBlock<std::int32_t>&)>& use) {
  if (volume.kind() != VolumeKind::labels) throw std::logic_error("label slabs of an image volume");
  slabs(*openvdb::GridBase::constGrid<openvdb::Int32Grid>(VdbAccess::grid(volume)), box, std::max(1, depth), use);
}

DenseBlock<float> read_image_block(const Volume& volume, const IndexBox& box) {
  if (volume.kind() != VolumeKind::image) throw std::logic_error("read_image_block on a labels volume");
  return with_grid(volume,
                   [&](const auto& grid) { return read_block<std::decay_t<decltype(grid)>, float>(grid, box); });
}

DenseBlock<std::int32_t> read_label_block(const Volume& volume, const IndexBox& box) {
  if (volume.kind() != VolumeKind::labels) throw std::logic_error("read_label_block on an image volume");
  auto grid = openvdb::GridBase::constGrid<openvdb::Int32Grid>(VdbAccess::grid(volume));
  return read_block<openvdb::Int32Grid, std::int32_t>(*grid, box);
}

Volume image_from_block(const DenseBlock<float>& block, const GridGeometry& geometry,
                        std::map<std::string, std::string> metadata) {
  return volume_from<openvdb::FloatGrid>(block, geometry, std::move(metadata));
}

Volume labels_from_block(const DenseBlock<std::int32_t>& block, const GridGeometry& geometry,
                         std::map<std::string, std::string> metadata) {
  return volume_from<openvdb::Int32Grid>(block, geometry, std::move(metadata));
}

template <class GridT>
void set_all(GridT& grid, const std::vector<std::array<int, 3>>& voxels, typename GridT::ValueType value) {
  auto access = grid.getAccessor();
  for (const auto& v : voxels) {
    const openvdb::Coord ijk(v[0], v[1], v[2]);
    if (value == typename GridT::ValueType(0)) {
      access.setValueOff(ijk, value);
    } else {
      access.setValue(ijk, value);
    }
  }
  if (value == typename GridT::ValueType(0)) openvdb::tools::pruneInactive(grid.tree());
}

void set_voxels(Volume& volume, const std::vector<std::array<int, 3>>& voxels, double value) {
  if (voxels.empty()) return;
  // An integer image that cannot hold the value becomes float32 first (exact for its values).
  if (volume.kind() == VolumeKind::image && volume.value_type() != ValueType::float32 &&
      !holds(volume.value_type(), value)) {
    volume = as_float32(std::move(volume));
  }
  with_grid(volume, [&](auto& grid) {
    using V = typename std::decay_t<decltype(grid)>::ValueType;
    set_all(grid, voxels, static_cast<V>(value));
  });
}

bool is_mask(const Volume& volume) {
  if (volume.kind() != VolumeKind::image) return false;
  return with_grid(volume, [](const auto& grid) {
    if (grid.tree().activeVoxelCount() == 0) return true;
    const auto range = openvdb::tools::minMax(grid.tree());
    return static_cast<double>(range.min()) == 255.0 && static_cast<double>(range.max()) == 255.0;
  });
}

}  // namespace core
