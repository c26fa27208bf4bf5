// Which labels vol2tet meshes, and the block of them it hands to CGAL.

#include "libcore/tetmesh/label_stages/selection.h"

#include <algorithm>
#include <array>
#include <climits>
#include <map>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/vdb_access.h"

namespace core::label_stages {

using detail::LabelBlock;

namespace {

constexpr int margin = 2;  // background voxels around the selection, so that every surface closes

// Calls use(box, subdomain) for every stored voxel or tile of a selected label, `box` its voxels.
template <class Tree, class Classify, class Use>
void for_each_selected(const Tree& tree, Classify& subdomain_of, Use&& use) {
  for (auto it = tree.cbeginValueOn(); it; ++it) {
    const std::uint8_t sub = subdomain_of(*it);
    if (sub != 0) use(it.getBoundingBox(), sub);
  }
}

// The block of the selected labels: two walks over the stored voxels (their box, then their
// subdomains), never a dense copy of the whole volume (which cost most of one tissue's time).
template <class Tree, class Classify>
void fill_block(const Tree& tree, Classify subdomain_of, const Volume& volume, Selection& s) {
  std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{INT32_MIN, INT32_MIN, INT32_MIN};
  for_each_selected(tree, subdomain_of, [&lo, &hi](const openvdb::CoordBBox& box, std::uint8_t) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], box.min()[a]), hi[a] = std::max(hi[a], box.max()[a]);
  });
  if (hi[0] < lo[0]) throw InputError("no voxel of the selected labels");
  LabelBlock& b = s.block;
  for (std::size_t a = 0; a < 3; ++a) {
    b.size[a] = hi[a] - lo[a] + 1 + 2 * margin;
    b.spacing[a] = volume.geometry().spacing[a];
    s.first[a] = lo[a] - margin;
  }
  b.subdomain.assign(
      static_cast<std::size_t>(b.size[0]) * static_cast<std::size_t>(b.size[1]) * static_cast<std::size_t>(b.size[2]),
      0);
  s.voxels.assign(s.label_of.size(), 0);
  for_each_selected(tree, subdomain_of, [&b, &s](const openvdb::CoordBBox& box, std::uint8_t sub) {
    for (int k = box.min().z(); k <= box.max().z(); ++k)
      for (int j = box.min().y(); j <= box.max().y(); ++j)
        for (int i = box.min().x(); i <= box.max().x(); ++i)
          b.subdomain[offset_of(b.size, i - s.first[0], j - s.first[1], k - s.first[2])] = sub;
    s.voxels[sub] += static_cast<std::size_t>(box.volume());
  });
  std::size_t selected = 0;
  for (std::size_t sub = 1; sub < s.voxels.size(); ++sub) selected += s.voxels[sub];
  std::size_t box_voxels = 1;  // the background's count is of the box without the margin
  for (std::size_t a = 0; a < 3; ++a) box_voxels *= static_cast<std::size_t>(hi[a] - lo[a] + 1);
  s.voxels[0] = box_voxels - selected;
}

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
  if (is_mask) {
    s.label_of.push_back(1);
    const auto grid = VdbAccess::float_image(volume);  // a mask of another value type (uint8 255s): a float copy
    fill_block(
        grid->tree(), [](float value) -> std::uint8_t { return value > 127.5f ? 1 : 0; }, volume, s);
  } else {
    for (const std::int32_t label : labels) s.label_of.push_back(label);
    // Label maps hold long runs of one value: the last one's subdomain is kept at hand.
    std::int32_t last_label = 0;
    std::uint8_t last_subdomain = 0;
    const auto subdomain_of = [&labels, &last_label, &last_subdomain](std::int32_t value) {
      if (value != last_label) {
        last_label = value;
        const auto it = std::lower_bound(labels.begin(), labels.end(), value);
        last_subdomain = it != labels.end() && *it == value ? static_cast<std::uint8_t>(it - labels.begin() + 1) : 0;
      }
      return last_subdomain;
    };
    const auto grid = openvdb::GridBase::constGrid<openvdb::Int32Grid>(VdbAccess::grid(volume));
    fill_block(grid->tree(), subdomain_of, volume, s);
  }
  return s;
}

}  // namespace core::label_stages
