// Each component's own Hausdorff distance: its marching-cubes vertices to its label's triangles.

#include "libcore/tetmesh/label_stages/component_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include "libcore/surface/closest_point.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/util/parallel_for.h"

namespace core::label_stages {

namespace {

struct Farthest {
  double squared = -1;
  std::size_t voxel = 0;  // of the component's side of the sample (ties: the first in block order)
  Vec3 point;
  std::size_t samples = 0;
};

// Keeps the larger distance; on equal distances, the sample of the earlier voxel.
void keep(Farthest& into, double squared, std::size_t voxel, const Vec3& point) {
  if (squared > into.squared || (squared == into.squared && voxel < into.voxel)) {
    into.squared = squared;
    into.voxel = voxel;
    into.point = point;
  }
}

}  // namespace

std::vector<ComponentDistance> component_distances(const detail::CgalMesh& m, const detail::LabelBlock& b,
                                                   const Components& c, const std::vector<bool>& is_dropped,
                                                   int threads) {
  // One tree per subdomain, of the triangles with that subdomain on either side.
  int subdomains = 0;
  for (const int s : c.subdomain) subdomains = std::max(subdomains, s + 1);
  std::vector<std::vector<std::size_t>> faces(static_cast<std::size_t>(subdomains));
  for (std::size_t f = 0; f < m.facets.size(); ++f)
    for (const int side : {m.facet_inner[f], m.facet_outer[f]})
      if (side > 0 && side < subdomains) faces[static_cast<std::size_t>(side)].push_back(f);
  SurfaceMesh all;
  all.points = m.points;
  all.triangles = m.facets;
  std::vector<std::unique_ptr<ClosestPointTree>> trees(static_cast<std::size_t>(subdomains));
  for (std::size_t s = 1; s < faces.size(); ++s)
    if (!faces[s].empty()) trees[s] = std::make_unique<ClosestPointTree>(all, faces[s]);

  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  const std::size_t steps[3] = {1, sy, sz};
  const double half[3] = {0.5 * b.spacing[0], 0.5 * b.spacing[1], 0.5 * b.spacing[2]};
  std::vector<Farthest> farthest(c.voxels.size());
  std::mutex merge;
  parallel_for(c.id.size(), threads, [&](std::size_t begin, std::size_t end) {
    std::vector<Farthest> local(c.voxels.size());
    std::vector<std::optional<Vec3>> hints(trees.size());
    for (std::size_t n = begin; n < end; ++n) {
      const std::int32_t id = c.id[n];
      if (id < 0 || is_dropped[static_cast<std::size_t>(id)]) continue;
      const int sub = b.subdomain[n];
      const Vec3 centre = local_of(b, n);
      // Labelled voxels keep off the block's faces (its margin): every neighbour exists.
      for (int axis = 0; axis < 3; ++axis)
        for (const int sign : {-1, 1}) {
          const std::size_t neighbour = sign < 0 ? n - steps[axis] : n + steps[axis];
          if (b.subdomain[neighbour] == sub) continue;
          Vec3 sample = centre;
          (axis == 0 ? sample.x : axis == 1 ? sample.y : sample.z) += sign * half[axis];
          Farthest& f = local[static_cast<std::size_t>(id)];
          ++f.samples;
          const auto& tree = trees[static_cast<std::size_t>(sub)];
          const double squared = tree ? tree->squared_distance(sample, hints[static_cast<std::size_t>(sub)])
                                      : std::numeric_limits<double>::infinity();
          keep(f, squared, n, sample);
        }
    }
    const std::lock_guard<std::mutex> lock(merge);
    for (std::size_t k = 0; k < local.size(); ++k) {
      farthest[k].samples += local[k].samples;
      if (local[k].squared >= 0) keep(farthest[k], local[k].squared, local[k].voxel, local[k].point);
    }
  });
  std::vector<ComponentDistance> out(c.voxels.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].samples = farthest[k].samples;
    if (farthest[k].squared > 0) out[k].max = std::sqrt(farthest[k].squared);
    out[k].farthest = farthest[k].point;
  }
  return out;
}

}  // namespace core::label_stages
