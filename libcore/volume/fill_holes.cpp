#include "libcore/volume/fill_holes.h"

#include <cstdint>
#include <functional>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/select.h"
#include "libcore/volume/voxel_runs.h"

namespace core {

FillHolesResult fill_holes(Volume& volume, Connectivity3D connectivity) {
  if (!is_mask(volume))
    throw UsageError("--fill-holes needs a mask (255 inside, 0 outside): select voxels with --label or --threshold before it");
  FillHolesResult result;
  const IndexBox stored = stored_bounds(volume);
  if (stored.is_empty()) return result;
  // One layer of background around the stored voxels joins every region open to the outside. That
  // layer is connected, and its first voxel is the block's first: the outside is component 0.
  const IndexBox box = stored.grown(1);
  VoxelRuns runs;
  runs.nx = box.size(0);
  runs.ny = box.size(1);
  for_each_slab(volume, box, 8, std::function<void(const DenseBlock<float>&)>([&](const DenseBlock<float>& slab) {
                  append_runs(slab.values.data(), slab.box.size(2), [](float v) { return v == 0.0f; }, runs);
                }));
  const RunComponents regions = run_components(runs, connectivity);
  result.holes = regions.sizes.size() - 1;
  std::vector<std::array<int, 3>> filled;
  const std::size_t rows = static_cast<std::size_t>(box.size(1)) * static_cast<std::size_t>(box.size(2));
  for (std::size_t row = 0; row < rows; ++row) {
    const int j = box.first[1] + static_cast<int>(row % static_cast<std::size_t>(box.size(1)));
    const int k = box.first[2] + static_cast<int>(row / static_cast<std::size_t>(box.size(1)));
    for (std::size_t r = runs.row_begin[row]; r < runs.row_begin[row + 1]; ++r)
      if (regions.of_run[r] != 0)
        for (int i = runs.first[r]; i <= runs.last[r]; ++i) filled.push_back({box.first[0] + i, j, k});
  }
  result.voxels = filled.size();
  set_voxels(volume, filled, mask_inside);
  return result;
}

}  // namespace core
