// The points CGAL shoots its first rays from: every component, every cavity, and thin parts.

#include "libcore/tetmesh/label_stages/seeds.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/tetmesh/label_stages/cavities.h"

namespace core::label_stages {

using detail::LabelBlock;

Seeds make_seeds(const LabelBlock& b, const Components& c, const std::vector<bool>& is_dropped,
                 const std::vector<std::uint8_t>& is_thin, int threads) {
  Seeds seeds;
  const double max_spacing = std::max({b.spacing[0], b.spacing[1], b.spacing[2]});
  for (std::size_t k = 0; k < c.voxels.size(); ++k)
    if (!is_dropped[k])
      seeds.points.push_back(
          {local_of(b, c.deepest[k]), (std::sqrt(static_cast<double>(c.depth[k])) + 2) * max_spacing});
  // Every cavity, from its voxel farthest from the labels.
  const Cavities cavities = find_cavities(b, threads);
  for (std::size_t k = 0; k < cavities.deepest.size(); ++k)
    seeds.points.push_back(
        {local_of(b, cavities.deepest[k]), (std::sqrt(static_cast<double>(cavities.depth[k])) + 2) * max_spacing});
  seeds.cavities = cavities.deepest.size();
  seeds.component_seeds = seeds.points.size();
  std::set<std::array<int, 3>> cells;
  for (std::size_t n = 0; n < is_thin.size(); ++n) {
    if (!is_thin[n]) continue;
    const Vec3 p = local_of(b, n);
    const std::array<int, 3> cell{static_cast<int>(std::lround(p.x / b.spacing[0])) / 3,
                                  static_cast<int>(std::lround(p.y / b.spacing[1])) / 3,
                                  static_cast<int>(std::lround(p.z / b.spacing[2])) / 3};
    if (cells.insert(cell).second) seeds.points.push_back({p, 3 * max_spacing, 0});
  }
  return seeds;
}

}  // namespace core::label_stages
