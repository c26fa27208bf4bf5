#include "libcore/surface/decimation_error_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "libcore/surface/triangle_geometry.h"

namespace core::decimation {
namespace {

constexpr int max_pieces_per_edge = 8;

struct Sphere {
  Vec3 centre;
  double radius;
};

Sphere bounding_sphere(const Triangle& t) {
  const Vec3 c = (1.0 / 3.0) * (t[0] + t[1] + t[2]);
  return {c, std::sqrt(std::max({squared_norm(t[0] - c), squared_norm(t[1] - c), squared_norm(t[2] - c)}))};
}

double longest_edge(const Triangle& t) {
  return std::sqrt(std::max({squared_norm(t[1] - t[0]), squared_norm(t[2] - t[1]), squared_norm(t[0] - t[2])}));
}

int pieces_per_edge(const Triangle& t, double d) {
  const double k = std::ceil(longest_edge(t) / d);
  return static_cast<int>(std::clamp(k, 1.0, static_cast<double>(max_pieces_per_edge)));
}

// Grid points of t cut into k x k pieces: point (i, j) = t0 + i/k (t1 - t0) + j/k (t2 - t0), i + j <= k,
// stored row by row.
void grid_points(const Triangle& t, int k, std::vector<Vec3>& out) {
  out.clear();
  const double step = 1.0 / k;
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; j + i <= k; ++j) {
      if (i == 0 && j == 0) {
        out.push_back(t[0]);
      } else if (i == k) {
        out.push_back(t[1]);
      } else if (j == k) {
        out.push_back(t[2]);
      } else {
        out.push_back(t[0] + (i * step) * (t[1] - t[0]) + (j * step) * (t[2] - t[0]));
      }
    }
  }
}

int grid_index(int i, int j, int k) { return i * (k + 1) - i * (i - 1) / 2 + j; }

// Calls f(a, b, c) with the grid indices of each of the k^2 pieces.
template <class F>
void for_each_piece(int k, F&& f) {
  for (int i = 0; i < k; ++i) {
    for (int j = 0; i + j < k; ++j) {
      f(grid_index(i, j, k), grid_index(i + 1, j, k), grid_index(i, j + 1, k));
      if (i + j + 1 < k) f(grid_index(i + 1, j, k), grid_index(i + 1, j + 1, k), grid_index(i, j + 1, k));
    }
  }
}

// Whether every piece of the grid has its three corners within sqrt(d2) of one of the targets.
// Targets are tested 64 at a time as bit masks per grid point.
template <class TargetOf>
bool pieces_covered(const std::vector<Vec3>& grid, int k, std::size_t n_targets, TargetOf target_of, double d2,
                    std::vector<std::uint64_t>& masks, std::vector<std::uint8_t>& piece_ok) {
  const std::size_t n_pieces = static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
  piece_ok.assign(n_pieces, 0);
  std::size_t remaining = n_pieces;
  for (std::size_t first = 0; first < n_targets && remaining > 0; first += 64) {
    const std::size_t count = std::min<std::size_t>(64, n_targets - first);
    masks.assign(grid.size(), 0);
    for (std::size_t t = 0; t < count; ++t) {
      const Triangle& tri = target_of(first + t);
      const std::uint64_t bit = std::uint64_t{1} << t;
      for (std::size_t p = 0; p < grid.size(); ++p) {
        if (squared_distance_to_triangle(grid[p], tri[0], tri[1], tri[2]) <= d2) masks[p] |= bit;
      }
    }
    std::size_t piece = 0;
    for_each_piece(k, [&](int a, int b, int c) {
      if (!piece_ok[piece] && (masks[static_cast<std::size_t>(a)] & masks[static_cast<std::size_t>(b)] &
                               masks[static_cast<std::size_t>(c)]) != 0) {
        piece_ok[piece] = 1;
        --remaining;
      }
      ++piece;
    });
  }
  return remaining == 0;
}

}  // namespace

ErrorBound::ErrorBound(const SurfaceMesh& input, double max_error)
    : points_(input.points),
      triangles_(input.triangles),
      centre_(input.triangles.size()),
      radius_(input.triangles.size()),
      d_(max_error),
      d2_(max_error * max_error),
      owned_(input.triangles.size()) {
  for (std::size_t f = 0; f < triangles_.size(); ++f) {
    const auto& t = triangles_[f];
    const Sphere s = bounding_sphere({points_[static_cast<std::size_t>(t[0])], points_[static_cast<std::size_t>(t[1])],
                                      points_[static_cast<std::size_t>(t[2])]});
    centre_[f] = s.centre;
    radius_[f] = s.radius;
    owned_[f].push_back(static_cast<int>(f));
  }
}

bool ErrorBound::covers_input_face(int input_face, const std::vector<Triangle>& new_faces, int* owner) {
  const auto& t = triangles_[static_cast<std::size_t>(input_face)];
  const Triangle tri = {points_[static_cast<std::size_t>(t[0])], points_[static_cast<std::size_t>(t[1])],
                        points_[static_cast<std::size_t>(t[2])]};
  // The owner is the new face nearest to the input face's centre; it is tried first.
  const Vec3 centre = (1.0 / 3.0) * (tri[0] + tri[1] + tri[2]);
  double best = std::numeric_limits<double>::infinity();
  int nearest = 0;
  for (std::size_t i = 0; i < new_faces.size(); ++i) {
    const auto& n = new_faces[i];
    const double d2 = squared_distance_to_triangle(centre, n[0], n[1], n[2]);
    if (d2 < best) {
      best = d2;
      nearest = static_cast<int>(i);
    }
  }
  *owner = nearest;
  if (best > d2_) return false;
  const auto& near = new_faces[static_cast<std::size_t>(nearest)];
  if (squared_distance_to_triangle(tri[0], near[0], near[1], near[2]) <= d2_ &&
      squared_distance_to_triangle(tri[1], near[0], near[1], near[2]) <= d2_ &&
      squared_distance_to_triangle(tri[2], near[0], near[1], near[2]) <= d2_) {
    return true;  // all three corners within D of one (convex) triangle: the whole face is
  }
  const int k = pieces_per_edge(tri, d_);
  grid_points(tri, k, grid_);
  return pieces_covered(
      grid_, k, new_faces.size(), [&](std::size_t i) -> const Triangle& { return new_faces[i]; }, d2_, masks_,
      piece_ok_);
}

bool ErrorBound::is_covered_by_input(const Triangle& t, const std::vector<int>& candidates) {
  const Sphere s = bounding_sphere(t);
  candidates_.clear();
  for (int c : candidates) {
    const double reach = s.radius + radius_[static_cast<std::size_t>(c)] + d_;
    if (squared_norm(centre_[static_cast<std::size_t>(c)] - s.centre) <= reach * reach) candidates_.push_back(c);
  }
  if (candidates_.empty()) return false;
  std::vector<Triangle> targets;
  targets.reserve(candidates_.size());
  for (int c : candidates_) {
    const auto& f = triangles_[static_cast<std::size_t>(c)];
    targets.push_back({points_[static_cast<std::size_t>(f[0])], points_[static_cast<std::size_t>(f[1])],
                       points_[static_cast<std::size_t>(f[2])]});
  }
  const int k = pieces_per_edge(t, d_);
  grid_points(t, k, grid_);
  return pieces_covered(
      grid_, k, targets.size(), [&](std::size_t i) -> const Triangle& { return targets[i]; }, d2_, masks_, piece_ok_);
}

bool ErrorBound::allows(const std::vector<int>& old_faces, const std::vector<Triangle>& new_faces) {
  pending_old_ = old_faces;
  pending_inputs_.clear();
  pending_owner_.clear();
  for (int f : old_faces) {
    const auto& owned = owned_[static_cast<std::size_t>(f)];
    pending_inputs_.insert(pending_inputs_.end(), owned.begin(), owned.end());
  }
  if (new_faces.empty()) return pending_inputs_.empty();
  // Input -> output: each covered input face within D of the new faces.
  for (int input_face : pending_inputs_) {
    int owner = 0;
    if (!covers_input_face(input_face, new_faces, &owner)) return false;
    pending_owner_.push_back(owner);
  }
  // Output -> input: each new face within D of the input faces it will cover.
  for (const Triangle& t : new_faces) {
    if (!is_covered_by_input(t, pending_inputs_)) return false;
  }
  return true;
}

void ErrorBound::commit(const std::vector<int>& new_ids) {
  for (int f : pending_old_) owned_[static_cast<std::size_t>(f)].clear();
  std::size_t largest = owned_.size();
  for (int id : new_ids) largest = std::max(largest, static_cast<std::size_t>(id) + 1);
  owned_.resize(largest);
  for (std::size_t i = 0; i < pending_inputs_.size(); ++i) {
    owned_[static_cast<std::size_t>(new_ids[static_cast<std::size_t>(pending_owner_[i])])].push_back(pending_inputs_[i]);
  }
  pending_old_.clear();
  pending_inputs_.clear();
  pending_owner_.clear();
}

}  // namespace core::decimation
