#include "libcore/volume/islands_2d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "libcore/cli/report.h"
#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/for_each_item.h"
#include "libcore/volume/voxel_runs.h"

namespace core {

namespace {

struct SliceResult {
  std::size_t islands = 0, voxels = 0;
  std::vector<std::array<int, 3>> replaced;  // block-relative (i, j, k)
};

// One slice of nx * ny values (i fastest): the regions of `island` and those of fewer than `area`
// pixels. VTK stops searching a region once it has `area` pixels and keeps it; sizing every region
// whole gives the same answer. Pixels outside `inner` (when given) belong to a region known to be
// large, which every region reaching them joins.
template <class T>
SliceResult clean_slice(const T* slice, int nx, int ny, int k, T island, const IslandRemoval& params,
                        const IndexBox* inner) {
  SliceResult result;
  const VoxelRuns runs = collect_runs(slice, nx, ny, 1, [island](T v) { return v == island; });
  const RunComponents regions = run_components_2d(runs, params.is_square);
  std::vector<bool> is_large(regions.sizes.size());
  for (std::size_t c = 0; c < regions.sizes.size(); ++c) is_large[c] = regions.sizes[c] >= static_cast<std::size_t>(params.area);
  if (inner)
    for (int j = 0; j < ny; ++j)
      for (std::size_t r = runs.row_begin[static_cast<std::size_t>(j)]; r < runs.row_begin[static_cast<std::size_t>(j) + 1]; ++r)
        if (j < inner->first[1] || j > inner->last[1] || runs.first[r] < inner->first[0] || runs.last[r] > inner->last[0])
          is_large[regions.of_run[r]] = true;
  for (std::size_t c = 0; c < regions.sizes.size(); ++c)
    if (!is_large[c]) ++result.islands, result.voxels += regions.sizes[c];
  for (int j = 0; j < ny; ++j)
    for (std::size_t r = runs.row_begin[static_cast<std::size_t>(j)]; r < runs.row_begin[static_cast<std::size_t>(j) + 1]; ++r)
      if (!is_large[regions.of_run[r]])
        for (int i = runs.first[r]; i <= runs.last[r]; ++i) result.replaced.push_back({i, j, k});
  return result;
}

// Whether every connected part of a slice outside the stored box's rectangle R has at least `area`
// pixels. That outside is one frame, or two strips when R spans the slice's width or height (with 4- or
// 8-connectivity alike), or nothing.
bool is_outside_large(const IndexBox& stored, const GridGeometry& g, int area) {
  const long long nx = g.size[0], ny = g.size[1];
  const long long w = stored.size(0), h = stored.size(1);
  std::vector<long long> parts;
  if (w == nx && h == ny) return true;
  if (w == nx) {
    parts = {nx * stored.first[1], nx * (ny - 1 - stored.last[1])};
  } else if (h == ny) {
    parts = {ny * stored.first[0], ny * (nx - 1 - stored.last[0])};
  } else {
    parts = {nx * ny - w * h};
  }
  for (long long p : parts)
    if (p > 0 && p < area) return false;
  return true;
}

template <class T>
IslandRemovalResult remove(Volume& volume, T island, T replace, const IslandRemoval& params) {
  const GridGeometry& g = volume.geometry();
  const IndexBox stored = stored_bounds(volume);
  IndexBox box = stored;
  std::optional<IndexBox> inner;
  if (island == T(0)) {
    // Regions of background reach past the stored voxels. Slices without a stored voxel are one
    // region of nx * ny pixels, replaced only when that is below the area: then take every slice.
    const double slice_pixels = static_cast<double>(g.size[0]) * static_cast<double>(g.size[1]);
    if (stored.is_empty() || slice_pixels < params.area) {
      box = extent_box(g);
    } else if (is_outside_large(stored, g, params.area)) {
      // Every region reaching past the stored box joins a large one: a margin of one pixel shows
      // which regions do.
      box = stored.grown({1, 1, 0}).clipped(g);
      inner = IndexBox{{stored.first[0] - box.first[0], stored.first[1] - box.first[1], 0},
                       {stored.last[0] - box.first[0], stored.last[1] - box.first[1], 0}};
    } else {
      box = IndexBox{{0, 0, stored.first[2]}, {g.size[0] - 1, g.size[1] - 1, stored.last[2]}};
    }
  }
  if (box.is_empty() || island == replace) return {};
  const int nx = box.size(0), ny = box.size(1), nz = box.size(2);
  const std::size_t slice_size = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<SliceResult> slices(static_cast<std::size_t>(nz));
  // Slabs of a few slices per thread: the memory of the slab, not of the box.
  const int depth = 4 * std::max(1, params.threads);
  for_each_slab(volume, box, depth, std::function<void(const DenseBlock<T>&)>([&](const DenseBlock<T>& slab) {
                  const int k0 = slab.box.first[2] - box.first[2];
                  for_each_item(static_cast<std::size_t>(slab.box.size(2)), params.threads, [&](std::size_t dk) {
                    slices[static_cast<std::size_t>(k0) + dk] =
                        clean_slice(slab.values.data() + dk * slice_size, nx, ny, k0 + static_cast<int>(dk), island,
                                    params, inner ? &*inner : nullptr);
                  });
                }));
  IslandRemovalResult result;
  std::vector<std::array<int, 3>> voxels;
  for (const auto& s : slices) {
    result.islands += s.islands;
    result.voxels += s.voxels;
    for (const auto& p : s.replaced) voxels.push_back({box.first[0] + p[0], box.first[1] + p[1], box.first[2] + p[2]});
  }
  // Small islands are few voxels: change them in place rather than rebuild the whole box.
  set_voxels(volume, voxels, static_cast<double>(replace));
  return result;
}

}  // namespace

IslandRemovalResult remove_islands_2d(Volume& volume, const IslandRemoval& params) {
  if (volume.kind() == VolumeKind::image)
    return remove<float>(volume, static_cast<float>(params.island_value), static_cast<float>(params.replace_value),
                         params);
  for (double v : {params.island_value, params.replace_value})
    if (v != std::floor(v) || std::abs(v) > 2147483647.0)
      throw UsageError("on a labels volume the island and replace values must be whole numbers, got " +
                       cli::format_number(v));
  return remove<std::int32_t>(volume, static_cast<std::int32_t>(params.island_value),
                              static_cast<std::int32_t>(params.replace_value), params);
}

}  // namespace core
