// Which labels vol2tet meshes, and the block of them it hands to CGAL.

#include "libcore/tetmesh/label_stages/selection.h"

#include <algorithm>
#include <map>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/volume/dense_block.h"

namespace core::label_stages {

using detail::LabelBlock;

namespace {

constexpr int margin = 2;  // background voxels around the selection, so that every surface closes

}  // namespace

std::vector<std::int32_t> labels_to_mesh(const Volume& volume, const LabelMeshParams& params, const std::string& name,
                                         bool& is_mask_volume) {
  std::vector<std::int32_t> labels = params.labels;
  is_mask_volume = volume.kind() == VolumeKind::image;
  if (is_mask_volume) {
    if (!is_mask(volume) || volume.stored_voxels() == 0)
      throw InputError("the volume holds an image, neither a 'labels' grid nor a 0/255 mask", {name});
    if (!labels.empty() && !(labels.size() == 1 && labels[0] == 1))
      throw UsageError("a mask has only label 1 (its voxels of 255)", {name});
    labels = {1};
  } else {
    const auto counts = volume.label_counts();
    if (counts.empty()) throw InputError("the volume holds no label", {name});
    if (labels.empty())
      for (const auto& [label, count] : counts) labels.push_back(label);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    for (const std::int32_t label : labels)
      if (counts.count(label) == 0)
        throw InputError("label " + std::to_string(label) +
                             " is not in the volume (labels present: " + labels_present_text(volume) + ")",
                         {name});
    if (labels.size() > 255) throw InputError("more than 255 labels selected", {name});
  }
  for (const auto& [label, size] : params.label_cell_size)
    if (std::find(labels.begin(), labels.end(), label) == labels.end())
      throw UsageError("a cell size is given for label " + std::to_string(label) + ", which is not selected");
  return labels;
}

Selection select_labels(const Volume& volume, const std::vector<std::int32_t>& labels, bool is_mask) {
  Selection s;
  s.label_of.push_back(0);
  const IndexBox stored = stored_bounds(volume);
  std::vector<std::uint8_t> source;  // subdomain per voxel of `stored`
  source.resize(stored.voxel_count());
  if (is_mask) {
    s.label_of.push_back(1);
    const DenseBlock<float> block = read_image_block(volume, stored);
    for (std::size_t n = 0; n < source.size(); ++n) source[n] = block.values[n] > 127.5f ? 1 : 0;
  } else {
    std::map<std::int32_t, std::uint8_t> subdomain;
    for (const std::int32_t label : labels) {
      subdomain.emplace(label, static_cast<std::uint8_t>(s.label_of.size()));
      s.label_of.push_back(label);
    }
    const DenseBlock<std::int32_t> block = read_label_block(volume, stored);
    for (std::size_t n = 0; n < source.size(); ++n) {
      const auto it = subdomain.find(block.values[n]);
      source[n] = it == subdomain.end() ? 0 : it->second;
    }
  }
  const std::array<int, 3> stored_size{stored.size(0), stored.size(1), stored.size(2)};
  std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{-1, -1, -1};
  for (int k = 0; k < stored_size[2]; ++k)
    for (int j = 0; j < stored_size[1]; ++j)
      for (int i = 0; i < stored_size[0]; ++i)
        if (source[offset_of(stored_size, i, j, k)] != 0) {
          const int ijk[3] = {i, j, k};
          for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
        }
  if (hi[0] < 0) throw InputError("no voxel of the selected labels");
  LabelBlock& b = s.block;
  for (std::size_t a = 0; a < 3; ++a) {
    b.size[a] = hi[a] - lo[a] + 1 + 2 * margin;
    b.spacing[a] = volume.geometry().spacing[a];
    s.first[a] = stored.first[a] + lo[a] - margin;
  }
  b.subdomain.assign(
      static_cast<std::size_t>(b.size[0]) * static_cast<std::size_t>(b.size[1]) * static_cast<std::size_t>(b.size[2]),
      0);
  s.voxels.assign(s.label_of.size(), 0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const std::uint8_t v = source[offset_of(stored_size, i, j, k)];
        b.subdomain[offset_of(b.size, i - lo[0] + margin, j - lo[1] + margin, k - lo[2] + margin)] = v;
        ++s.voxels[v];
      }
  return s;
}

}  // namespace core::label_stages
