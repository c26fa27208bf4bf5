#include "libcore/surface/marching_cubes_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core::mc {

namespace {

std::array<int, 3> corner_xyz(int corner) { return {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1}; }

Vec3 corner_point(int corner) {
  const auto c = corner_xyz(corner);
  return {double(c[0]), double(c[1]), double(c[2])};
}

// The axes other than `axis`, ascending.
std::array<int, 2> other_axes(int axis) {
  return axis == 0 ? std::array<int, 2>{1, 2} : axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1};
}

// Whether edge e lies on the face {coordinate `axis` == side}.
bool is_edge_on_face(int edge, int axis, int side) {
  const int edge_axis = edge / 4;
  if (edge_axis == axis) return false;
  return corner_xyz(edge_corners(edge)[0])[static_cast<std::size_t>(axis)] == side;
}

bool share_face(int a, int b) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      if (is_edge_on_face(a, axis, side) && is_edge_on_face(b, axis, side)) return true;
  return false;
}

Vec3 edge_middle(int edge) {
  const auto c = edge_corners(edge);
  return 0.5 * (corner_point(c[0]) + corner_point(c[1]));
}

double smallest_angle(Vec3 a, Vec3 b, Vec3 c) {
  auto angle = [](Vec3 p, Vec3 q, Vec3 r) {
    const Vec3 u = q - p, v = r - p;
    const double cosine = dot(u, v) / (norm(u) * norm(v));
    return std::acos(std::max(-1.0, std::min(1.0, cosine)));
  };
  return std::min(angle(a, b, c), std::min(angle(b, c, a), angle(c, a, b)));
}

struct Segment {
  int from, to;  // cube edges
};

// The oriented contour segments on the six faces of `pattern`. A segment runs along m x n, where n
// is the face's outward normal and m points, within the face, from the inside corners to the outside
// ones: the inside part of the cube is bounded by the surface and by the inside part of the cube's
// faces, which induce opposite orientations on the curve between them, so the surface (normal from
// inside to outside, right-hand rule) traverses it against the face's counter-clockwise sense.
std::vector<Segment> face_segments(int pattern) {
  auto is_inside = [pattern](int corner) { return ((pattern >> corner) & 1) != 0; };
  std::vector<Segment> segments;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Vec3 normal = axis == 0 ? Vec3{1, 0, 0} : axis == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
      if (side == 0) normal = -1.0 * normal;
      std::vector<int> corners, crossings;
      for (int c = 0; c < 8; ++c)
        if (corner_xyz(c)[static_cast<std::size_t>(axis)] == side) corners.push_back(c);
      for (int e = 0; e < 12; ++e) {
        if (!is_edge_on_face(e, axis, side)) continue;
        const auto ends = edge_corners(e);
        if (is_inside(ends[0]) != is_inside(ends[1])) crossings.push_back(e);
      }
      std::vector<std::pair<Segment, Vec3>> pieces;  // segment and m
      if (crossings.size() == 2) {
        Vec3 in{}, out{};
        int n_in = 0, n_out = 0;
        for (int c : corners) {
          if (is_inside(c)) {
            in = in + corner_point(c);
            ++n_in;
          } else {
            out = out + corner_point(c);
            ++n_out;
          }
        }
        pieces.push_back({{crossings[0], crossings[1]}, (1.0 / n_out) * out - (1.0 / n_in) * in});
      } else if (crossings.size() == 4) {
        // Ambiguous face: cut off each inside corner, keeping them separated.
        Vec3 centre{};
        for (int c : corners) centre = centre + 0.25 * corner_point(c);
        for (int c : corners) {
          if (!is_inside(c)) continue;
          std::vector<int> around;
          for (int e : crossings) {
            const auto ends = edge_corners(e);
            if (ends[0] == c || ends[1] == c) around.push_back(e);
          }
          if (around.size() != 2) throw std::logic_error("marching cubes table: bad ambiguous face");
          pieces.push_back({{around[0], around[1]}, centre - corner_point(c)});
        }
      } else if (!crossings.empty()) {
        throw std::logic_error("marching cubes table: a face with an odd number of crossings");
      }
      for (auto [segment, m] : pieces) {
        const Vec3 direction = edge_middle(segment.to) - edge_middle(segment.from);
        if (dot(direction, cross(m, normal)) < 0) std::swap(segment.from, segment.to);
        segments.push_back(segment);
      }
    }
  }
  return segments;
}

// Triangulates the loop (cube edges in order) without diagonals inside a face, preferring the
// largest smallest angle for vertices at edge middles (dynamic programming over sub-polygons).
std::vector<std::array<int, 3>> fill_loop(const std::vector<int>& loop) {
  const int n = static_cast<int>(loop.size());
  if (n < 3) throw std::logic_error("marching cubes table: a loop of fewer than 3 edges");
  auto is_allowed = [&](int a, int b) {
    const int gap = (b - a + n) % n;
    return gap == 1 || gap == n - 1 || !share_face(loop[static_cast<std::size_t>(a)], loop[static_cast<std::size_t>(b)]);
  };
  constexpr double none = -1.0;
  std::vector<double> quality(static_cast<std::size_t>(n * n), none);
  std::vector<int> split(static_cast<std::size_t>(n * n), -1);
  auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
  for (int i = 0; i + 1 < n; ++i) quality[at(i, i + 1)] = 10.0;  // an edge: nothing to fill
  for (int length = 2; length < n; ++length) {
    for (int i = 0; i + length < n; ++i) {
      const int j = i + length;
      if (!is_allowed(i, j)) continue;
      for (int k = i + 1; k < j; ++k) {
        if (quality[at(i, k)] < 0 || quality[at(k, j)] < 0) continue;
        const double q = std::min({smallest_angle(edge_middle(loop[static_cast<std::size_t>(i)]),
                                                  edge_middle(loop[static_cast<std::size_t>(k)]),
                                                  edge_middle(loop[static_cast<std::size_t>(j)])),
                                   quality[at(i, k)], quality[at(k, j)]});
        if (q > quality[at(i, j)] + 1e-9) {  // ties keep the first k: the table does not depend on rounding
          quality[at(i, j)] = q;
          split[at(i, j)] = k;
        }
      }
    }
  }
  if (quality[at(0, n - 1)] < 0) throw std::logic_error("marching cubes table: a loop cannot be filled");
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::pair<int, int>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int k = split[at(i, j)];
    triangles.push_back({loop[static_cast<std::size_t>(i)], loop[static_cast<std::size_t>(k)], loop[static_cast<std::size_t>(j)]});
    todo.push_back({k, j});
    todo.push_back({i, k});
  }
  return triangles;
}

CubeCase derive_case(int pattern) {
  const std::vector<Segment> segments = face_segments(pattern);
  std::array<int, 12> next;
  next.fill(-1);
  for (const Segment& s : segments) {
    if (next[static_cast<std::size_t>(s.from)] != -1)
      throw std::logic_error("marching cubes table: two segments leave edge " + std::to_string(s.from));
    next[static_cast<std::size_t>(s.from)] = s.to;
  }
  CubeCase result;
  std::array<bool, 12> is_used{};
  for (int start = 0; start < 12; ++start) {
    if (next[static_cast<std::size_t>(start)] < 0 || is_used[static_cast<std::size_t>(start)]) continue;
    std::vector<int> loop;
    for (int e = start; !is_used[static_cast<std::size_t>(e)]; e = next[static_cast<std::size_t>(e)]) {
      if (e < 0) throw std::logic_error("marching cubes table: an open contour");
      is_used[static_cast<std::size_t>(e)] = true;
      loop.push_back(e);
    }
    for (const auto& t : fill_loop(loop)) {
      if (result.n_triangles >= kMaxCaseTriangles) throw std::logic_error("marching cubes table: too many triangles");
      for (int c = 0; c < 3; ++c)
        result.edges[static_cast<std::size_t>(3 * result.n_triangles + c)] = static_cast<std::uint8_t>(t[static_cast<std::size_t>(c)]);
      ++result.n_triangles;
    }
  }
  return result;
}

}  // namespace

std::array<int, 2> edge_corners(int edge) {
  const int axis = edge / 4, q = edge % 4;
  const auto others = other_axes(axis);
  std::array<int, 3> c{0, 0, 0};
  c[static_cast<std::size_t>(others[0])] = q & 1;
  c[static_cast<std::size_t>(others[1])] = q >> 1;
  const int lower = c[0] + 2 * c[1] + 4 * c[2];
  return {lower, lower + (1 << axis)};
}

const std::array<CubeCase, 256>& cube_cases() {
  static const std::array<CubeCase, 256> table = [] {
    std::array<CubeCase, 256> cases;
    for (int pattern = 0; pattern < 256; ++pattern) cases[static_cast<std::size_t>(pattern)] = derive_case(pattern);
    return cases;
  }();
  return table;
}

}  // namespace core::mc
