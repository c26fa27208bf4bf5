#include "libcore/surface/junction_point.h"

#include <algorithm>
#include <cmath>

#include "libcore/surface/triangle_geometry.h"

namespace core {

namespace {

// The largest weighted squared distance, or any value above `bound` as soon as one exceeds it.
double largest_squared(const std::vector<OwnSurface>& surfaces, Vec3 p, double bound) {
  double largest = 0;
  for (const OwnSurface& surface : surfaces) {
    if (surface.triangles.empty()) continue;
    double nearest = INFINITY;
    for (const auto& t : surface.triangles)
      nearest = std::min(nearest, squared_distance_to_triangle(p, t[0], t[1], t[2]));
    largest = std::max(largest, surface.weight * surface.weight * nearest);
    if (largest > bound) break;
  }
  return largest;
}

}  // namespace

double largest_distance(const std::vector<OwnSurface>& surfaces, Vec3 p) {
  return std::sqrt(largest_squared(surfaces, p, INFINITY));
}

Vec3 minimax_point(const std::vector<OwnSurface>& surfaces, Vec3 start, Vec3 lo, Vec3 hi) {
  const auto clamp = [&](Vec3 p) {
    return Vec3{std::clamp(p.x, lo.x, hi.x), std::clamp(p.y, lo.y, hi.y), std::clamp(p.z, lo.z, hi.z)};
  };
  Vec3 best = clamp(start);
  double best_value = largest_squared(surfaces, best, INFINITY);
  const double side = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  for (double step = 0.25 * side; step > side / 256 && best_value > 0; step *= 0.5) {
    for (bool moved = true; moved;) {
      moved = false;
      Vec3 candidate_best = best;
      double candidate_value = best_value;
      for (int d = 0; d < 27; ++d) {
        if (d == 13) continue;  // no move
        const Vec3 direction = {double(d % 3 - 1), double(d / 3 % 3 - 1), double(d / 9 - 1)};
        const Vec3 candidate = clamp(best + step * direction);
        if (candidate == best) continue;
        const double value = largest_squared(surfaces, candidate, candidate_value);
        if (value < candidate_value - 1e-18) {
          candidate_value = value;
          candidate_best = candidate;
        }
      }
      if (candidate_value < best_value) {
        best = candidate_best;
        best_value = candidate_value;
        moved = true;
      }
    }
  }
  return best;
}

}  // namespace core
