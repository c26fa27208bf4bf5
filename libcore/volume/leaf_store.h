#pragma once
//! \file Internal: voxel values kept 8^3 block by 8^3 block in their own value type, without OpenVDB's
//! per-leaf bookkeeping (a leaf node and its buffer are two allocations, 128 bytes beside a 16-bit
//! leaf's 1 KB of values: 12% of a dense CT). VolumeBuilder fills one; the Volume it makes holds it
//! until a grid is asked for, and the .vdb writer streams it region by region instead.
//!
//! A store is the tree VolumeBuilder would have built, described by what built it: the blocks of each
//! slab (empty, one uniform value, or 512 values in OpenVDB's leaf order), and the fills, applied after
//! them. Any part of it can be built as the very nodes the whole grid would hold (build_region), so a
//! writer can hand OpenVDB one 128^3 node at a time and get the bytes of the whole grid.
//! It includes OpenVDB: include it from .cpp files only.

#include <openvdb/openvdb.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "libcore/volume/volume.h"

namespace core {

class LeafStore {
 public:
  //! Edge of the nodes the store is built in (the level-1 internal nodes of OpenVDB's 5-4-3 tree).
  static constexpr int region_dim = 128;
  //! Edge of a top-level internal node.
  static constexpr int top_dim = 4096;

  LeafStore(const GridGeometry& geometry, ValueType type);

  ValueType type() const { return type_; }
  const GridGeometry& geometry() const { return geometry_; }

  //! Stores slices [k0, k0 + depth) (k0 a multiple of 8; size[0] * size[1] * depth values, i
  //! fastest) as from_dense would: 0 not stored, a block of one value other than 0 as a tile. The
  //! values are cast to type(), which must hold them.
  void add_slab(int k0, int depth, const float* values);
  void add_slab(int k0, int depth, const std::int32_t* values);
  //! Sets every voxel of `box` to `value` (after the slabs, as OpenVDB's Tree::fill).
  void fill(const openvdb::CoordBBox& box, double value);
  //! Casts every value to `to`, which must hold them: slab by slab, one slab beside the store.
  void convert_to(ValueType to);
  //! Smallest and largest value stored, 0 included.
  ValueRange value_range() const;

  //! The whole grid, as VolumeBuilder made it: leaves added slab by slab (each slab's values freed
  //! once its leaves exist), the fills, tiles pruned. The store is empty afterwards.
  openvdb::GridBase::Ptr take_grid();

  //! Origins of the level-1 nodes that hold something, in the order of OpenVDB's file (the top-level
  //! node first, then x, y, z).
  std::vector<openvdb::Coord> regions() const;
  //! Builds into `into` (an empty grid of type()) the nodes of the whole grid inside the level-1 node
  //! at `origin`: the same leaves, tiles and values, pruned as the whole grid is.
  void build_region(openvdb::GridBase& into, const openvdb::Coord& origin) const;

  //! What one region is in the whole grid: a level-1 node, or a tile of the top-level node.
  struct Region {
    openvdb::Coord origin;
    bool is_node = true;
    double tile = 0;  //!< the tile's value when !is_node
    bool is_active_tile = false;
  };
  //! The facts of the whole grid OpenVDB's writer states (active voxels, their bounding box, memory
  //! of the tree), and each region's kind: one pass of build_region over the regions, done once.
  struct Summary {
    openvdb::Index64 active_voxels = 0;
    openvdb::CoordBBox bbox;  //!< OpenVDB's empty box when nothing is stored
    openvdb::Index64 memory_bytes = 0;
    std::vector<Region> regions;
  };
  const Summary& summary() const;

  //! Bytes the store holds now: its values (the leaves' own bytes, in type()), the block index of
  //! each slab, tiles and fills (not the grid it would build: see summary().memory_bytes).
  std::size_t held_bytes() const;

 private:
  // One slab of blocks (columns x rows of 8x8 columns of voxels, 8 slices deep).
  struct Slab {
    std::vector<std::int32_t> blocks;  // per block: -1 empty, >= 0 its leaf in `values`, <= -2 tile -2 - t
    std::vector<double> tiles;
    std::unique_ptr<unsigned char[]> values;  // leaves of 512 values of type_, OpenVDB's leaf order
    std::size_t leaf_count = 0;
  };
  struct Fill {
    openvdb::CoordBBox box;
    double value;
  };

  template <class V, class T>
  void add(int k0, int depth, const T* values);
  // Adds slab s's leaves and tiles inside `box` (whole blocks) to `into`.
  template <class GridT>
  void add_blocks(GridT& into, std::size_t s, const openvdb::CoordBBox& box) const;
  template <class GridT>
  void add_fills(GridT& into, const openvdb::CoordBBox& box) const;
  template <class GridT>
  Summary summarise() const;

  int columns() const { return (geometry_.size[0] + 7) / 8; }
  int rows() const { return (geometry_.size[1] + 7) / 8; }

  GridGeometry geometry_;
  ValueType type_;
  std::vector<Slab> slabs_;
  std::vector<Fill> fills_;
  mutable std::once_flag summarised_;
  mutable Summary summary_;
};

}  // namespace core
