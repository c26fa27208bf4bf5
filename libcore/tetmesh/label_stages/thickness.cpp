// Where parts of the labels are 1-2 voxels thick, and where sizes are finer around them.

#include "libcore/tetmesh/label_stages/thickness.h"

#include <algorithm>
#include <cmath>

#include "libcore/util/parallel_for.h"
#include "libcore/volume/distance_transform.h"

namespace core::label_stages {

using detail::LabelBlock;

namespace {

constexpr std::size_t min_thin_part = 20;  // voxels

// Voxels with a 6-neighbour of another subdomain (background included).
std::vector<std::uint8_t> boundary_voxels(const LabelBlock& b) {
  std::vector<std::uint8_t> is_boundary(b.subdomain.size(), 0);
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
    const std::uint8_t v = b.subdomain[n];
    if (v == 0) continue;
    for (const std::size_t m : {n - 1, n + 1, n - sy, n + sy, n - sz, n + sz})
      if (b.subdomain[m] != v) {
        is_boundary[n] = 1;
        break;
      }
  }
  return is_boundary;
}

}  // namespace

ThinParts find_thin_parts(LabelBlock& b, Components& c, std::size_t n_subdomains, const LabelMeshParams& params) {
  const std::vector<std::uint8_t> is_boundary = boundary_voxels(b);
  const std::vector<std::int32_t> to_boundary = squared_distances(is_boundary, b.size, params.threads);
  for (std::size_t n = 0; n < b.subdomain.size(); ++n) {
    if (b.subdomain[n] == 0) continue;
    const auto k = static_cast<std::size_t>(c.id[n]);
    if (to_boundary[n] > c.depth[k]) c.depth[k] = to_boundary[n], c.deepest[k] = n;
  }
  if (params.grading > 0) {
    b.depth.resize(b.subdomain.size());
    for (std::size_t n = 0; n < b.subdomain.size(); ++n)
      b.depth[n] =
          static_cast<std::uint8_t>(std::min(255.0, std::floor(std::sqrt(static_cast<double>(to_boundary[n])))));
  }
  ThinParts thin;
  thin.per_subdomain.assign(n_subdomains, 0);
  if (!params.thin_sizing) return thin;
  // Farther than sqrt(3) from every interior voxel = no interior voxel in the 3x3x3 cube around it
  // (squared distances 0-3 are exactly its offsets): a look at 27 voxels, not a distance transform.
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  const auto is_interior = [&b, &is_boundary](std::size_t m) { return b.subdomain[m] != 0 && !is_boundary[m]; };
  std::vector<std::uint8_t>& is_thin = thin.is_thin;
  is_thin.assign(b.subdomain.size(), 0);
  parallel_for(b.subdomain.size(), params.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t n = begin; n < end; ++n) {
      if (b.subdomain[n] == 0 || is_interior(n)) continue;  // labelled voxels lie inside the margin
      bool is_near_interior = false;
      for (int dk = -1; dk <= 1 && !is_near_interior; ++dk)
        for (int dj = -1; dj <= 1 && !is_near_interior; ++dj)
          for (int di = -1; di <= 1 && !is_near_interior; ++di)
            is_near_interior = is_interior(n + static_cast<std::size_t>(di) + static_cast<std::size_t>(dj) * sy +
                                           static_cast<std::size_t>(dk) * sz);
      is_thin[n] = is_near_interior ? 0 : 1;
    }
  });
  // Scattered thin voxels are the staircase of a segmentation's surface, not sheets or vessels:
  // only thin parts of at least min_thin_part voxels (6-connected) get the finer sizes, which
  // would otherwise multiply the tets of every tissue.
  std::vector<std::size_t> part, stack;
  for (std::size_t start = 0; start < is_thin.size(); ++start) {
    if (is_thin[start] != 1) continue;
    part.clear();
    stack.assign(1, start);
    is_thin[start] = 2;
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      part.push_back(n);
      for (const std::size_t m : {n - 1, n + 1, n - sy, n + sy, n - sz, n + sz})
        if (is_thin[m] == 1) is_thin[m] = 2, stack.push_back(m);
    }
    const bool is_part = part.size() >= min_thin_part;
    for (const std::size_t n : part) {
      is_thin[n] = is_part ? 3 : 0;
      if (is_part) ++thin.voxels, ++thin.per_subdomain[b.subdomain[n]];
    }
  }
  for (auto& v : is_thin) v = v == 3;
  std::vector<std::size_t> voxels(n_subdomains, 0);
  for (const std::uint8_t v : b.subdomain) ++voxels[v];
  thin.is_thin_label.assign(n_subdomains, false);
  for (std::size_t s = 1; s < n_subdomains; ++s) {
    thin.is_thin_label[s] =
        static_cast<double>(thin.per_subdomain[s]) >= kThinLabelFraction * static_cast<double>(voxels[s]) &&
        thin.per_subdomain[s] > 0;
    if (thin.is_thin_label[s]) thin.thin_label_voxels += thin.per_subdomain[s];
  }
  if (thin.voxels > 0) {
    // Sizes are looked up at the nearest voxel of points on and near the surface: the fine region
    // reaches two voxels around the thin parts, into their neighbours and the background.
    // Within squared distance 4 of a thin voxel: the 33 offsets of that ball around each (thin voxels
    // are labelled, two or more voxels inside the block's faces).
    b.is_fine.assign(b.subdomain.size(), 0);
    std::vector<std::size_t> ball;
    for (int dk = -2; dk <= 2; ++dk)
      for (int dj = -2; dj <= 2; ++dj)
        for (int di = -2; di <= 2; ++di)
          if (di * di + dj * dj + dk * dk <= 4)
            ball.push_back(static_cast<std::size_t>(di) + static_cast<std::size_t>(dj) * sy +
                           static_cast<std::size_t>(dk) * sz);
    for (std::size_t n = 0; n < is_thin.size(); ++n) {
      if (!is_thin[n]) continue;
      const std::uint8_t code = thin.is_thin_label[b.subdomain[n]] ? detail::kFineThinLabel : detail::kFineThinPart;
      for (const std::size_t d : ball)
        if (b.is_fine[n + d] != detail::kFineThinLabel) b.is_fine[n + d] = code;
    }
  }
  return thin;
}

}  // namespace core::label_stages
