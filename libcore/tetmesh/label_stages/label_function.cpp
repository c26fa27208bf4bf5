// The labelling function of vol2tet's domain: a strength-weighted trilinear vote of the voxels.

#include "libcore/tetmesh/label_stages/label_function.h"

#include <array>
#include <cmath>
#include <cstddef>

#include "libcore/tetmesh/label_stages/block_index.h"

namespace core::detail {

namespace {

// Strength by number of convex edges (only 0, 1, 2, 3, 4, 5, 8 and 12 occur). Fitted on the exact
// volume the function encloses (sampled 12^3-16^3 per cell) around: a lone voxel, 1x1 and 2x2 rods
// of 4 and 8 voxels, a 2^3 cube, 6x6 sheets one and three voxels thick, a 1x2 bar, an L of 1x1 rods;
// each ends within 2% of its voxels (label_function_test).
constexpr std::array<double, 13> kStrength = {1, 1.25, 1.4, 1.55, 1.63, 1.7, 1, 1, 1.95, 1, 1, 1, 2.4};

}  // namespace

double strength_of(int convex_edges, double gain) {
  return 1 + gain * (kStrength[static_cast<std::size_t>(convex_edges)] - 1);
}

int subdomain_at(const LabelBlock& block, const Vec3& local) {
  const double u[3] = {local.x / block.spacing[0], local.y / block.spacing[1], local.z / block.spacing[2]};
  int base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(u[a]);
    if (!(f >= 0) || f + 1 > block.size[static_cast<std::size_t>(a)] - 1) return 0;  // the margin is background
    base[a] = static_cast<int>(f);
    frac[a] = u[a] - f;
  }
  const bool is_weighted = !block.strength.empty();
  int labels[8];
  double weights[8];
  int n = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const std::size_t at = label_stages::offset_of(block.size, base[0] + di, base[1] + dj, base[2] + dk);
    const int label = block.subdomain[at];
    double w = (di ? frac[0] : 1 - frac[0]) * (dj ? frac[1] : 1 - frac[1]) * (dk ? frac[2] : 1 - frac[2]);
    if (is_weighted && block.strength[at] != 0) w *= strength_of(block.strength[at], block.strength_gain);
    int m = 0;
    while (m < n && labels[m] != label) ++m;
    if (m == n) {
      labels[n] = label;
      weights[n++] = 0;
    }
    weights[m] += w;
  }
  int best = 0;
  for (int m = 1; m < n; ++m)
    if (weights[m] > weights[best]) best = m;
  return labels[best];
}

}  // namespace core::detail

namespace core::label_stages {

std::vector<std::uint8_t> voxel_strengths(const detail::LabelBlock& b, double min_thin_fraction, bool with_crevices) {
  std::vector<std::uint8_t> code(b.subdomain.size(), 0);
  const std::size_t nx = static_cast<std::size_t>(b.size[0]), ny = static_cast<std::size_t>(b.size[1]),
                    nz = static_cast<std::size_t>(b.size[2]);
  if (nx < 3 || ny < 3 || nz < 3) return code;
  const std::size_t step[3] = {1, nx, nx * ny};
  // Per voxel, how many of its 6-neighbours along each axis belong to another subdomain (0-2 each,
  // two bits per axis); 0 = an interior voxel. The outer layer counts as interior.
  std::vector<std::uint8_t> foreign(b.subdomain.size(), 0);
  for (std::size_t k = 1; k + 1 < nz; ++k)
    for (std::size_t j = 1; j + 1 < ny; ++j)
      for (std::size_t i = 1; i + 1 < nx; ++i) {
        const std::size_t n = i + step[1] * j + step[2] * k;
        const std::uint8_t v = b.subdomain[n];
        int bits = 0;
        for (int a = 0; a < 3; ++a)
          bits |= (int{b.subdomain[n - step[a]] != v} + int{b.subdomain[n + step[a]] != v}) << (2 * a);
        foreign[n] = static_cast<std::uint8_t>(bits);
      }
  // No interior voxel of subdomain `value` in the 3x3x3 cube around voxel n.
  const auto is_thin = [&](std::size_t n, std::uint8_t value) {
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const std::size_t m = n + static_cast<std::size_t>(di) + static_cast<std::size_t>(dj) * step[1] +
                                static_cast<std::size_t>(dk) * step[2];
          if (foreign[m] == 0 && b.subdomain[m] == value) return false;
        }
    return true;
  };
  // Voxel n's convex edges: an edge between two foreign neighbours on different axes.
  const auto convex_edges = [&](std::size_t n) {
    const int fx = foreign[n] & 3, fy = (foreign[n] >> 2) & 3, fz = foreign[n] >> 4;
    return static_cast<std::uint8_t>(fx * fy + fy * fz + fz * fx);
  };
  // Labels on both sides along two axes or three: a pit or a hole one voxel wide, which open
  // background may adjoin (so the voxel need not be thin), as at a pit in a vessel's wall.
  const auto is_pit = [&](std::size_t n) {
    return int{(foreign[n] & 3) == 2} + int{((foreign[n] >> 2) & 3) == 2} + int{(foreign[n] >> 4) == 2} >= 2;
  };
  std::vector<std::size_t> voxels(256, 0), thin(256, 0);
  for (std::size_t k = 1; k + 1 < nz; ++k)
    for (std::size_t j = 1; j + 1 < ny; ++j)
      for (std::size_t i = 1; i + 1 < nx; ++i) {
        const std::size_t n = i + step[1] * j + step[2] * k;
        const std::uint8_t v = b.subdomain[n];
        if (v == 0) continue;
        ++voxels[v];
        if (foreign[n] == 0) continue;
        // Thin: a part at most two voxels thick.
        if (!is_thin(n, v)) continue;
        ++thin[v];
        code[n] = convex_edges(n);
      }
  // Only labels made of thin parts: in thicker ones the staircase's concave voxel edges gain about
  // what its convex ones lose (the frog's organs are within 1% of their voxels as they are), and a
  // surface that followed every corner of the staircase would cost facets.
  for (std::size_t n = 0; n < code.size(); ++n) {
    const std::uint8_t v = b.subdomain[n];
    if (code[n] != 0 && static_cast<double>(thin[v]) < min_thin_fraction * static_cast<double>(voxels[v])) code[n] = 0;
  }
  if (with_crevices) {
    // A crevice between strengthened voxels (background one voxel wide, with labels on two opposite
    // sides) would be pushed shut from both walls and its end: its own thin voxels count their convex
    // edges too, where a strengthened voxel is a 6-neighbour.
    for (std::size_t k = 1; k + 1 < nz; ++k)
      for (std::size_t j = 1; j + 1 < ny; ++j)
        for (std::size_t i = 1; i + 1 < nx; ++i) {
          const std::size_t n = i + step[1] * j + step[2] * k;
          if (b.subdomain[n] != 0 || foreign[n] == 0) continue;
          bool is_beside = false;
          for (int a = 0; a < 3; ++a)
            for (const std::size_t m : {n - step[a], n + step[a]})
              is_beside = is_beside || (code[m] != 0 && b.subdomain[m] != 0);
          if (!is_beside) continue;
          if (is_thin(n, 0) || is_pit(n)) code[n] = convex_edges(n);
        }
  }
  return code;
}

}  // namespace core::label_stages
