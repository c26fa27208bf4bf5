#include <openvdb/io/Compression.h>
#include <openvdb/io/DelayedLoadMetadata.h>
#include <openvdb/io/Stream.h>

#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "formats/vdb_store_detail.h"
#include "libcore/errors.h"
#include "libcore/volume/vdb_access.h"

namespace formats::detail {
namespace {

using Region = core::LeafStore::Region;

template <class GridT>
using TopNode = typename GridT::TreeType::RootNodeType::ChildNodeType;
template <class GridT>
using RegionNode = typename TopNode<GridT>::ChildNodeType;

openvdb::Coord top_of(const openvdb::Coord& c) { return c & ~(core::LeafStore::top_dim - 1); }

// The regions of one top-level node: [begin, end) of the summary's regions.
struct Top {
  openvdb::Coord origin;
  std::size_t begin = 0, end = 0;
};

std::vector<Top> tops_of(const std::vector<Region>& regions) {
  std::vector<Top> tops;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const openvdb::Coord top = top_of(regions[r].origin);
    if (tops.empty() || tops.back().origin != top) tops.push_back({top, r, r});
    tops.back().end = r + 1;
  }
  return tops;
}

template <class T>
void put(std::ostream& os, const T& value) {
  os.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

// The region's level-1 node, built alone (its tree lives in `grid`).
template <class GridT>
const RegionNode<GridT>& region_node(const core::LeafStore& store, GridT& grid, const openvdb::Coord& origin) {
  grid.tree().clear();
  store.build_region(grid, origin);
  const auto* node = grid.tree().template probeConstNode<RegionNode<GridT>>(origin);
  if (!node) throw std::logic_error("LeafStore: a region without its node");
  return *node;
}

// As InternalNode::writeTopology of a top-level node whose children are the regions' nodes: its
// masks and its tile values (0 where a child is), then the children's structure.
template <class GridT>
void write_top_topology(const core::LeafStore& store, const std::vector<Region>& regions, const Top& top,
                        std::ostream& os) {
  using TopT = TopNode<GridT>;
  using V = typename GridT::ValueType;
  typename TopT::NodeMaskType child_mask, value_mask;
  std::vector<V> values(TopT::NUM_VALUES, V(0));
  for (std::size_t r = top.begin; r < top.end; ++r) {
    const openvdb::Index n = TopT::coordToOffset(regions[r].origin);
    if (regions[r].is_node) {
      child_mask.setOn(n);
    } else {
      values[n] = static_cast<V>(regions[r].tile);
      if (regions[r].is_active_tile) value_mask.setOn(n);
    }
  }
  child_mask.save(os);
  value_mask.save(os);
  openvdb::io::writeCompressedValues(os, values.data(), TopT::NUM_VALUES, value_mask, child_mask, false);
  GridT grid(V(0));
  for (std::size_t r = top.begin; r < top.end; ++r)
    if (regions[r].is_node) region_node(store, grid, regions[r].origin).writeTopology(os, false);
}

template <class GridT>
void write_tree(const core::LeafStore& store, std::ostream& os) {
  using V = typename GridT::ValueType;
  const std::vector<Region>& regions = store.summary().regions;
  const std::vector<Top> tops = tops_of(regions);
  // RootNode::writeTopology: background, tile and child counts, each child after its origin.
  const V background(0);
  openvdb::io::setGridBackgroundValuePtr(os, &background);
  put(os, background);
  put(os, openvdb::Index(0));
  put(os, static_cast<openvdb::Index>(tops.size()));
  for (const Top& top : tops) {
    os.write(reinterpret_cast<const char*>(top.origin.asPointer()), 3 * sizeof(openvdb::Int32));
    write_top_topology<GridT>(store, regions, top, os);
  }
  // Tree::writeBuffers: every leaf's mask and values, node by node in the same order.
  GridT grid(V(0));
  for (const Region& region : regions)
    if (region.is_node) region_node(store, grid, region.origin).writeBuffers(os, false);
  openvdb::io::setGridBackgroundValuePtr(os, nullptr);
}

// Archive::writeGrid states, for float and int32 grids, each leaf's compression mask and compressed
// size in the grid's metadata ("file_delayed_load"), in the order the leaves are written.
template <class GridT>
constexpr bool has_delayed_load_metadata =
    std::is_same_v<GridT, openvdb::FloatGrid> || std::is_same_v<GridT, openvdb::Int32Grid>;

template <class GridT>
openvdb::io::DelayedLoadMetadata delayed_load_of(const core::LeafStore& store, std::uint32_t compression) {
  using V = typename GridT::ValueType;
  using LeafT = typename GridT::TreeType::LeafNodeType;
  using MaskT = typename LeafT::NodeMaskType;
  std::vector<openvdb::io::DelayedLoadMetadata::MaskType> masks;
  std::vector<openvdb::io::DelayedLoadMetadata::CompressedSizeType> sizes;
  const bool is_compressed = (compression & (openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ZIP)) != 0;
  GridT grid(V(0));
  for (const Region& region : store.summary().regions) {
    if (!region.is_node) continue;
    const auto& node = region_node(store, grid, region.origin);
    for (auto leaf = node.cbeginChildOn(); leaf; ++leaf) {
      const openvdb::io::MaskCompress<V, MaskT> mask(leaf->valueMask(), MaskT(), leaf->buffer().data(), V(0));
      masks.push_back(static_cast<openvdb::io::DelayedLoadMetadata::MaskType>(mask.metadata));
      if (is_compressed)
        sizes.push_back(static_cast<openvdb::io::DelayedLoadMetadata::CompressedSizeType>(
            openvdb::io::writeCompressedValuesSize(const_cast<V*>(leaf->buffer().data()), LeafT::SIZE,
                                                   leaf->valueMask(), mask.metadata, false, compression) +
            8));
    }
  }
  openvdb::io::DelayedLoadMetadata metadata;
  metadata.resizeMask(masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i) metadata.setMask(i, masks[i]);
  if (!masks.empty() && is_compressed) {
    metadata.resizeCompressedSize(sizes.size());
    for (std::size_t i = 0; i < sizes.size(); ++i) metadata.setCompressedSize(i, sizes[i]);
  }
  return metadata;
}

std::string meta_bytes(const openvdb::GridBase& grid) {
  std::ostringstream out(std::ios::binary);
  grid.writeMeta(out);
  return out.str();
}

// io::Stream's bytes for an empty grid of the same type and metadata, which are the store's grid's
// up to the tree but for the delayed-load metadata: header, grid descriptor, compression flags, the
// grid's metadata (`named`'s; the statistics OpenVDB computes from a tree are in it already, and
// the shell's delayed-load record is empty), transform; then the tree's buffer count (1) and an empty
// root. Returns the bytes before the tree's root, with `metadata` (the real delayed-load record)
// in place of the shell's.
template <class GridT>
std::string head_of(const GridT& named, const openvdb::io::DelayedLoadMetadata* delayed, std::uint32_t& compression) {
  std::ostringstream buffer(std::ios::binary);
  openvdb::io::Stream stream(buffer);
  stream.setGridStatsMetadataEnabled(false);
  compression = stream.compression();
  stream.write(openvdb::GridCPtrVec{named.copyGrid()});
  const std::string bytes = buffer.str();

  const openvdb::GridBase::Ptr shell = openvdb::ConstPtrCast<openvdb::GridBase>(named.copyGrid());
  const openvdb::GridBase::Ptr real = openvdb::ConstPtrCast<openvdb::GridBase>(named.copyGrid());
  if (delayed) {
    shell->insertMeta(openvdb::GridBase::META_FILE_DELAYED_LOAD, openvdb::io::DelayedLoadMetadata());
    real->insertMeta(openvdb::GridBase::META_FILE_DELAYED_LOAD, *delayed);
  }
  const std::string shell_meta = meta_bytes(*shell);
  std::ostringstream transform(std::ios::binary);
  named.writeTransform(transform);
  const std::size_t root = sizeof(typename GridT::ValueType) + 2 * sizeof(openvdb::Index);
  const std::string tail = transform.str() + std::string("\x01\0\0\0", 4) + std::string(root, '\0');
  const std::size_t meta_at = bytes.size() - std::min(bytes.size(), tail.size() + shell_meta.size());
  if (bytes.size() < tail.size() + shell_meta.size() ||
      bytes.compare(bytes.size() - tail.size(), tail.size(), tail) != 0 ||
      bytes.compare(meta_at, shell_meta.size(), shell_meta) != 0)
    throw core::OutputError("unexpected layout of OpenVDB's grid header");
  return bytes.substr(0, meta_at) + meta_bytes(*real) + transform.str() + std::string("\x01\0\0\0", 4);
}

}  // namespace

bool is_streamable(const core::LeafStore& store) {
  const std::vector<Region>& regions = store.summary().regions;
  constexpr std::size_t per_top = (core::LeafStore::top_dim / core::LeafStore::region_dim) *
                                  (core::LeafStore::top_dim / core::LeafStore::region_dim) *
                                  (core::LeafStore::top_dim / core::LeafStore::region_dim);
  for (const Top& top : tops_of(regions)) {
    if (top.end - top.begin < per_top) continue;
    bool is_uniform = true;
    for (std::size_t r = top.begin; r < top.end && is_uniform; ++r)
      is_uniform = !regions[r].is_node && regions[r].tile == regions[top.begin].tile &&
                   regions[r].is_active_tile == regions[top.begin].is_active_tile;
    if (is_uniform) return false;
  }
  return true;
}

void write_stored_volume(const core::LeafStore& store, const openvdb::MetaMap& metadata, std::ostream& os) {
  const core::LeafStore::Summary& summary = store.summary();
  core::with_grid_type(store.type(), [&](auto tag) {
    using GridT = typename decltype(tag)::type;
    using V = typename GridT::ValueType;
    auto shell = GridT::create(V(0));
    shell->setTransform(core::VdbAccess::transform_of(store.geometry()));
    // As Archive::writeGrid's addStatsMetadata and file_compression would state them.
    openvdb::MetaMap meta = metadata;
    meta.insertMeta(openvdb::GridBase::META_FILE_BBOX_MIN, openvdb::Vec3IMetadata(summary.bbox.min().asVec3i()));
    meta.insertMeta(openvdb::GridBase::META_FILE_BBOX_MAX, openvdb::Vec3IMetadata(summary.bbox.max().asVec3i()));
    meta.insertMeta(openvdb::GridBase::META_FILE_MEM_BYTES,
                    openvdb::Int64Metadata(static_cast<openvdb::Int64>(summary.memory_bytes)));
    meta.insertMeta(openvdb::GridBase::META_FILE_VOXEL_COUNT,
                    openvdb::Int64Metadata(static_cast<openvdb::Int64>(summary.active_voxels)));
    const std::uint32_t compression = openvdb::io::Archive::DEFAULT_COMPRESSION_FLAGS;
    meta.insertMeta(openvdb::GridBase::META_FILE_COMPRESSION,
                    openvdb::StringMetadata(openvdb::io::compressionToString(compression)));
    const auto named = openvdb::GridBase::grid<GridT>(shell->copyGridReplacingMetadata(meta));
    std::unique_ptr<openvdb::io::DelayedLoadMetadata> delayed;
    if constexpr (has_delayed_load_metadata<GridT>)
      delayed = std::make_unique<openvdb::io::DelayedLoadMetadata>(delayed_load_of<GridT>(store, compression));
    std::uint32_t stream_compression = 0;
    const std::string head = head_of(*named, delayed.get(), stream_compression);
    if (stream_compression != compression) throw core::OutputError("unexpected OpenVDB compression flags");
    os.write(head.data(), static_cast<std::streamsize>(head.size()));
    // The stream state OpenVDB's node writers read: the compression and the background.
    openvdb::io::StreamMetadata::Ptr stream_metadata(new openvdb::io::StreamMetadata);
    openvdb::io::setStreamMetadataPtr(os, stream_metadata, /*transfer=*/false);
    openvdb::io::setDataCompression(os, compression);
    try {
      write_tree<GridT>(store, os);
    } catch (...) {
      openvdb::io::clearStreamMetadataPtr(os);
      throw;
    }
    openvdb::io::clearStreamMetadataPtr(os);
  });
}

}  // namespace formats::detail
