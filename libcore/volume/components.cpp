#include "libcore/volume/components.h"

#include <cstdint>
#include <functional>
#include <vector>

#include "libcore/volume/dense_block.h"
#include "libcore/volume/voxel_runs.h"

namespace core {

namespace {

// Labels the components of the stored voxels, asks `keep(sizes)` which stay (flag c for component
// c, numbered in scan order of their first voxel) and, when `out` is given, clears the others there.
template <class T, class Keep>
ComponentResult filter(const Volume& volume, Volume* out, Connectivity3D connectivity, Keep&& keep) {
  ComponentResult result;
  const IndexBox box = stored_bounds(volume);
  if (box.is_empty()) return result;
  VoxelRuns runs;
  runs.nx = box.size(0);
  runs.ny = box.size(1);
  for_each_slab(volume, box, 8, std::function<void(const DenseBlock<T>&)>([&](const DenseBlock<T>& slab) {
                  append_runs(slab.values.data(), slab.box.size(2), [](T v) { return v != T(0); }, runs);
                }));
  const RunComponents components = run_components(runs, connectivity);
  const std::vector<std::size_t>& sizes = components.sizes;
  result.components = sizes.size();
  for (std::size_t s : sizes) result.largest = std::max(result.largest, s);
  const std::vector<bool> kept = keep(sizes);
  for (std::size_t c = 0; c < sizes.size(); ++c)
    if (!kept[c]) ++result.removed_components, result.removed_voxels += sizes[c];
  if (result.removed_voxels == 0 || out == nullptr) return result;
  std::vector<std::array<int, 3>> removed;
  removed.reserve(result.removed_voxels);
  const std::size_t rows = static_cast<std::size_t>(box.size(1)) * static_cast<std::size_t>(box.size(2));
  for (std::size_t row = 0; row < rows; ++row) {
    const int j = box.first[1] + static_cast<int>(row % static_cast<std::size_t>(box.size(1)));
    const int k = box.first[2] + static_cast<int>(row / static_cast<std::size_t>(box.size(1)));
    for (std::size_t r = runs.row_begin[row]; r < runs.row_begin[row + 1]; ++r)
      if (!kept[components.of_run[r]])
        for (int i = runs.first[r]; i <= runs.last[r]; ++i) removed.push_back({box.first[0] + i, j, k});
  }
  set_voxels(*out, removed, 0.0);
  return result;
}

template <class Keep>
ComponentResult filter_any(const Volume& volume, Volume* out, Connectivity3D connectivity, Keep&& keep) {
  if (volume.kind() == VolumeKind::image) return filter<float>(volume, out, connectivity, keep);
  return filter<std::int32_t>(volume, out, connectivity, keep);
}

}  // namespace

ComponentResult keep_largest_component(Volume& volume, Connectivity3D connectivity) {
  return filter_any(volume, &volume, connectivity, [](const std::vector<std::size_t>& sizes) {
    std::size_t best = 0;  // the first of the largest: components are numbered in scan order
    for (std::size_t c = 1; c < sizes.size(); ++c)
      if (sizes[c] > sizes[best]) best = c;
    std::vector<bool> kept(sizes.size(), false);
    if (!sizes.empty()) kept[best] = true;
    return kept;
  });
}

ComponentResult remove_small_components(Volume& volume, std::size_t min_voxels, Connectivity3D connectivity) {
  return filter_any(volume, &volume, connectivity, [min_voxels](const std::vector<std::size_t>& sizes) {
    std::vector<bool> kept(sizes.size());
    for (std::size_t c = 0; c < sizes.size(); ++c) kept[c] = sizes[c] >= min_voxels;
    return kept;
  });
}

ComponentResult count_components(const Volume& volume, Connectivity3D connectivity) {
  return filter_any(volume, nullptr, connectivity, [](const std::vector<std::size_t>& sizes) {
    return std::vector<bool>(sizes.size(), true);
  });
}

}  // namespace core
