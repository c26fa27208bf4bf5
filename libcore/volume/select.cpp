#include "libcore/volume/select.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "libcore/cli/report.h"
#include "libcore/errors.h"
#include "libcore/volume/step_values.h"
#include "libcore/volume/vdb_access.h"

namespace core {

namespace {

// The mask of the voxels `is_selected` accepts. When it accepts the background (0), every voxel of
// the extent that is not stored is inside too: start from a full extent (tiles, cheap) and cut out the
// stored voxels that are not selected.
template <class GridT, class Select>
openvdb::FloatGrid::Ptr mask_of(const GridT& grid, const GridGeometry& geometry, Select&& is_selected) {
  const bool has_background = grid.tree().activeVoxelCount() < geometry.voxel_count();
  const bool fills_background = has_background && is_selected(typename GridT::ValueType(0));
  auto mask = openvdb::FloatGrid::create(0.0f);
  if (fills_background)
    mask->fill(openvdb::CoordBBox(openvdb::Coord(0),
                                  openvdb::Coord(geometry.size[0] - 1, geometry.size[1] - 1, geometry.size[2] - 1)),
               mask_inside, true);
  std::vector<openvdb::CoordBBox> tiles;  // filled after the accessor is done with the tree
  {
    auto out = mask->getAccessor();
    for (auto it = grid.cbeginValueOn(); it; ++it) {
      if (is_selected(*it) == fills_background) continue;  // already right
      if (!it.isVoxelValue()) {
        tiles.push_back(it.getBoundingBox());
      } else if (fills_background) {
        out.setValueOff(it.getCoord(), 0.0f);
      } else {
        out.setValue(it.getCoord(), mask_inside);
      }
    }
  }
  for (const auto& tile : tiles) mask->fill(tile, fills_background ? 0.0f : mask_inside, !fills_background);
  if (fills_background) openvdb::tools::pruneInactive(mask->tree());
  return mask;
}

Volume mask_volume(openvdb::FloatGrid::Ptr mask, const Volume& like) {
  return VdbAccess::make(mask, like.geometry(), like.metadata());
}

std::string number_text(double value) {
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  return cli::format_number(value, 10);
}

}  // namespace

std::vector<std::int32_t> parse_label_list(const std::string& text, const std::string& option) {
  std::vector<std::int32_t> labels;
  for (const std::string& part : split_commas(text)) {
    const int label = parse_whole(part, option, "whole-number labels L[,L2,...]");
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
  }
  return labels;
}

ValueInterval parse_interval(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  const std::string what = "an inclusive range LO:HI (an empty end is unbounded)";
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos || text == ":")
    throw UsageError(option + " wants " + what + ", got '" + text + "'");
  const std::string low = text.substr(0, colon), high = text.substr(colon + 1);
  constexpr double infinity = std::numeric_limits<double>::infinity();
  ValueInterval range{low.empty() ? -infinity : parse_decimal(low, option, what),
                      high.empty() ? infinity : parse_decimal(high, option, what)};
  if (range.low > range.high) throw UsageError(option + " range " + text + " is empty (LO > HI)");
  return range;
}

Volume select_labels(const Volume& volume, const std::vector<std::int32_t>& labels) {
  if (volume.kind() != VolumeKind::labels)
    throw UsageError("--label needs a labels volume, this is an image: select with --threshold LO:HI");
  const auto counts = volume.label_counts();
  const bool has_background = volume.stored_voxels() < volume.geometry().voxel_count();
  for (std::int32_t label : labels) {
    const bool is_present = label == 0 ? has_background : counts.count(label) > 0;
    if (is_present) continue;
    std::string present;
    if (has_background) present = "0";
    for (const auto& entry : counts) present += (present.empty() ? "" : ", ") + std::to_string(entry.first);
    throw InputError("label " + std::to_string(label) +
                     " is not in the volume; labels present: " + (present.empty() ? std::string("none") : present));
  }
  std::vector<std::int32_t> sorted = labels;
  std::sort(sorted.begin(), sorted.end());
  auto grid = openvdb::GridBase::constGrid<openvdb::Int32Grid>(VdbAccess::grid(volume));
  return mask_volume(mask_of(*grid, volume.geometry(),
                             [&](std::int32_t v) { return std::binary_search(sorted.begin(), sorted.end(), v); }),
                     volume);
}

Volume select_interval(const Volume& volume, const ValueInterval& range) {
  auto inside = [&](double v) { return range.low <= v && v <= range.high; };
  Volume mask;
  if (volume.kind() == VolumeKind::labels) {
    auto grid = openvdb::GridBase::constGrid<openvdb::Int32Grid>(VdbAccess::grid(volume));
    mask = mask_volume(
        mask_of(*grid, volume.geometry(), [&](std::int32_t v) { return inside(static_cast<double>(v)); }), volume);
  } else {
    mask = with_grid(volume, [&](const auto& grid) {
      return mask_volume(mask_of(grid, volume.geometry(), [&](auto v) { return inside(static_cast<double>(v)); }),
                         volume);
    });
  }
  if (mask.stored_voxels() == 0) {
    const ValueRange values = volume.value_range();
    throw InputError("no voxel has a value in " + number_text(range.low) + ":" + number_text(range.high) +
                     "; the values range from " + number_text(values.min) + " to " + number_text(values.max));
  }
  return mask;
}

}  // namespace core
