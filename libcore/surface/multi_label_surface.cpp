#include "libcore/surface/multi_label_surface.h"

#include <algorithm>
#include <array>
#include <climits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "libcore/errors.h"
#include "libcore/surface/marching_cubes_table.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/volume.h"

namespace core {
namespace {

// A cube corner c = x + 2 y + 4 z, as the case table numbers it.
Vec3 corner_offset(int c) { return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; }

// The table's edge between two corners that differ in one axis.
int edge_between(int c0, int c1) {
  const int lower = std::min(c0, c1), bit = c0 ^ c1;
  const int axis = bit == 1 ? 0 : bit == 2 ? 1 : 2;
  int q = 0, shift = 0;
  for (int other = 0; other < 3; ++other) {
    if (other == axis) continue;
    q |= ((lower >> other) & 1) << shift++;
  }
  return 4 * axis + q;
}

// Builds the surface while the cubes are swept: shared vertices on lattice
// edges and faces.
class Builder {
 public:
  Builder(const DenseBlock<std::int32_t>& block) : block_(block) {
    nx_ = block.box.size(0);
    ny_ = block.box.size(1);
  }

  void cube(int i, int j, int k, MultiLabelStats& stats) {
    for (int c = 0; c < 8; ++c) label_[c] = at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
    std::array<std::int32_t, 8> distinct = label_;
    std::sort(distinct.begin(), distinct.end());
    const auto n_distinct = static_cast<int>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
    if (n_distinct == 1) return;
    origin_ = {i, j, k};
    if (n_distinct == 2) {
      ++stats.two_label_cubes;
      two_label_cube(distinct[1], distinct[0]);
    } else {
      ++stats.junction_cubes;
      junction_cube();
    }
  }

  SurfaceMesh take(const GridGeometry& geometry) {
    SurfaceMesh mesh;
    mesh.points.reserve(index_points_.size());
    for (const Vec3& p : index_points_)
      mesh.points.push_back(
          geometry.to_world(p.x + block_.box.first[0], p.y + block_.box.first[1], p.z + block_.box.first[2]));
    const auto& d = geometry.direction;
    const auto& h = geometry.spacing;
    const double det =
        (d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) + d[2] * (d[3] * d[7] - d[4] * d[6])) *
        h[0] * h[1] * h[2];
    if (det < 0)  // a left-handed grid turns every triangle inside out
      for (auto& t : triangles_) std::swap(t[1], t[2]);
    mesh.triangles = std::move(triangles_);
    mesh.region = std::move(region_);
    mesh.region2 = std::move(region2_);
    return mesh;
  }

 private:
  std::int32_t at(int i, int j, int k) const {
    return block_.values[static_cast<std::size_t>(i) +
                         static_cast<std::size_t>(nx_) * (static_cast<std::size_t>(j) +
                                                          static_cast<std::size_t>(ny_) * static_cast<std::size_t>(k))];
  }
  std::uint64_t lattice_key(const std::array<int, 3>& p, int axis) const {
    return ((static_cast<std::uint64_t>(p[2]) * static_cast<std::uint64_t>(ny_) + static_cast<std::uint64_t>(p[1])) *
                static_cast<std::uint64_t>(nx_) +
            static_cast<std::uint64_t>(p[0])) *
               3 +
           static_cast<std::uint64_t>(axis);
  }
  int new_point(const Vec3& p) {
    if (index_points_.size() >= static_cast<std::size_t>(INT_MAX))
      throw ProcessingError("the surface has more than 2^31 - 1 vertices");
    index_points_.push_back(p);
    return static_cast<int>(index_points_.size() - 1);
  }
  Vec3 cube_origin() const { return {double(origin_[0]), double(origin_[1]), double(origin_[2])}; }

  // The vertex at the midpoint of the cube's edge e (shared by the four cubes
  // around it).
  int edge_vertex(int e) {
    const int lower = mc::edge_corners(e)[0], axis = e / 4;
    const std::array<int, 3> p = {origin_[0] + (lower & 1), origin_[1] + ((lower >> 1) & 1),
                                  origin_[2] + ((lower >> 2) & 1)};
    const auto [it, is_new] = edge_vertices_.try_emplace(lattice_key(p, axis), 0);
    if (is_new) {
      it->second =
          new_point({p[0] + (axis == 0 ? 0.5 : 0.0), p[1] + (axis == 1 ? 0.5 : 0.0), p[2] + (axis == 2 ? 0.5 : 0.0)});
    }
    return it->second;
  }

  void add_triangle(int a, int b, int c, std::int32_t region, std::int32_t region2) {
    triangles_.push_back({a, b, c});
    region_.push_back(region);
    region2_.push_back(region2);
  }

  // The marching-cubes case of the larger label: normals from it towards the
  // smaller one.
  void two_label_cube(std::int32_t larger, std::int32_t smaller) {
    int index = 0;
    for (int c = 0; c < 8; ++c)
      if (label_[c] == larger) index |= 1 << c;
    const mc::CubeCase& cube_case = mc::cube_cases()[static_cast<std::size_t>(index)];
    for (int t = 0; t < cube_case.n_triangles; ++t)
      add_triangle(edge_vertex(cube_case.edges[3 * t]), edge_vertex(cube_case.edges[3 * t + 1]),
                   edge_vertex(cube_case.edges[3 * t + 2]), larger, smaller);
  }

  // A contour segment on a face: from p to q with label `left` on its left seen
  // from outside the cube.
  struct Segment {
    int p, q;  // local points: 0..11 the edges' midpoints, 12..17 the faces'
               // meeting points
    std::int32_t left, right;
  };

  void junction_cube() {
    std::array<int, 18> vertex;
    vertex.fill(-1);
    std::array<Vec3, 18> local{};  // cube-local positions of the points used
    for (int e = 0; e < 12; ++e) {
      const auto ends = mc::edge_corners(e);
      local[static_cast<std::size_t>(e)] = 0.5 * (corner_offset(ends[0]) + corner_offset(ends[1]));
    }
    std::vector<Segment> segments;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) face_contour(axis, side, vertex, local, segments);

    // Pieces of the contour: one inner point each.
    std::array<int, 18> parent;
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&parent](int x) {
      while (parent[static_cast<std::size_t>(x)] != x)
        x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      return x;
    };
    for (const Segment& s : segments) parent[static_cast<std::size_t>(find(s.p))] = find(s.q);
    std::array<Vec3, 18> sum{};
    std::array<int, 18> count{};
    for (int e = 0; e < 12; ++e) {
      if (vertex[static_cast<std::size_t>(e)] < 0) continue;
      const auto r = static_cast<std::size_t>(find(e));
      sum[r] = sum[r] + local[static_cast<std::size_t>(e)];
      ++count[r];
    }
    std::array<int, 18> apex;
    apex.fill(-1);
    for (const Segment& s : segments) {
      const auto r = static_cast<std::size_t>(find(s.p));
      if (apex[r] < 0) apex[r] = new_point(cube_origin() + (1.0 / count[r]) * sum[r]);
      const std::int32_t region = std::max(s.left, s.right), region2 = std::min(s.left, s.right);
      // The triangle (p, q, apex) faces the left side of p -> q (the face seen
      // from outside).
      const int p = vertex[static_cast<std::size_t>(s.p)], q = vertex[static_cast<std::size_t>(s.q)];
      if (region2 == s.left)
        add_triangle(p, q, apex[r], region, region2);
      else
        add_triangle(q, p, apex[r], region, region2);
    }
  }

  // The contour on the face normal to `axis` at coordinate `side` (0 or 1) of
  // the cube.
  void face_contour(int axis, int side, std::array<int, 18>& vertex, std::array<Vec3, 18>& local,
                    std::vector<Segment>& segments) {
    const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
    // Corners in cyclic order of the face's (b, c) coordinates, so both cubes
    // on the face see the same order.
    const std::array<int, 4> corner = {side << axis, (side << axis) | (1 << b), (side << axis) | (1 << b) | (1 << c),
                                       (side << axis) | (1 << c)};
    std::array<std::int32_t, 4> l;
    for (int n = 0; n < 4; ++n)
      l[static_cast<std::size_t>(n)] = label_[static_cast<std::size_t>(corner[static_cast<std::size_t>(n)])];
    std::array<std::int32_t, 4> distinct = l;
    std::sort(distinct.begin(), distinct.end());
    const auto n_distinct = static_cast<int>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
    if (n_distinct == 1) return;
    const double outward = side == 1 ? 1.0 : -1.0;
    const Vec3 normal = {axis == 0 ? outward : 0.0, axis == 1 ? outward : 0.0, axis == 2 ? outward : 0.0};
    std::array<int, 4> edge;  // edge n joins corners n and n + 1
    for (int n = 0; n < 4; ++n)
      edge[static_cast<std::size_t>(n)] =
          edge_between(corner[static_cast<std::size_t>(n)], corner[static_cast<std::size_t>((n + 1) % 4)]);
    const auto use_edge = [&](int e) {
      if (vertex[static_cast<std::size_t>(e)] < 0) vertex[static_cast<std::size_t>(e)] = edge_vertex(e);
      return e;
    };
    // A segment p -> q with the label of corner `probe` on its side.
    const auto add = [&](int p, int q, int probe, std::int32_t other) {
      const Vec3 pp = local[static_cast<std::size_t>(p)], qq = local[static_cast<std::size_t>(q)];
      const bool is_left = dot(cross(normal, qq - pp), corner_offset(corner[static_cast<std::size_t>(probe)]) - pp) > 0;
      const std::int32_t mine = l[static_cast<std::size_t>(probe)];
      segments.push_back(is_left ? Segment{p, q, mine, other} : Segment{p, q, other, mine});
    };
    const bool is_ambiguous = n_distinct == 2 && l[0] == l[2] && l[1] == l[3];
    // Two labels on one diagonal, background on the other (A 0 B 0): the background stays joined
    // and A's and B's corners are cut off, as each one's own marching-cubes surface cuts it; A and B
    // do not meet on the face. (With a label C in place of the background, joining C takes C as far
    // from its own surface as a meeting point takes A and B: the meeting point stays.)
    const bool is_joined_diagonal = n_distinct == 3 && ((l[0] == l[2] && l[0] == 0) || (l[1] == l[3] && l[1] == 0));
    if (is_joined_diagonal) {
      for (int n = l[0] == l[2] ? 1 : 0; n < 4; n += 2)
        add(use_edge(edge[static_cast<std::size_t>((n + 3) % 4)]), use_edge(edge[static_cast<std::size_t>(n)]), n,
            l[static_cast<std::size_t>((n + 1) % 4)]);
    } else if (n_distinct == 2 && !is_ambiguous) {
      int first = -1, second = -1;
      for (int n = 0; n < 4; ++n)
        if (l[static_cast<std::size_t>(n)] != l[static_cast<std::size_t>((n + 1) % 4)])
          (first < 0 ? first : second) = n;
      add(use_edge(edge[static_cast<std::size_t>(first)]), use_edge(edge[static_cast<std::size_t>(second)]), 0,
          l[0] == distinct[0] ? distinct[1] : distinct[0]);
    } else if (is_ambiguous) {
      // The larger label's two corners are cut off, as marching cubes does for
      // the inside corners.
      const int start = l[0] == distinct[1] ? 0 : 1;
      for (int n = start; n < 4; n += 2)
        add(use_edge(edge[static_cast<std::size_t>((n + 3) % 4)]), use_edge(edge[static_cast<std::size_t>(n)]), n,
            distinct[0]);
    } else {
      // Three or four labels meet at one point of the face.
      const int f = 12 + 2 * axis + side;
      Vec3 mean{};
      int crossings = 0;
      for (int n = 0; n < 4; ++n)
        if (l[static_cast<std::size_t>(n)] != l[static_cast<std::size_t>((n + 1) % 4)]) {
          mean = mean + local[static_cast<std::size_t>(edge[static_cast<std::size_t>(n)])];
          ++crossings;
        }
      local[static_cast<std::size_t>(f)] = (1.0 / crossings) * mean;
      std::array<int, 3> key = origin_;
      key[static_cast<std::size_t>(axis)] += side;
      const auto [it, is_new] = face_points_.try_emplace(lattice_key(key, axis), 0);
      if (is_new) it->second = new_point(cube_origin() + local[static_cast<std::size_t>(f)]);
      vertex[static_cast<std::size_t>(f)] = it->second;
      for (int n = 0; n < 4; ++n) {
        const std::int32_t here = l[static_cast<std::size_t>(n)], next = l[static_cast<std::size_t>((n + 1) % 4)];
        if (here != next) add(use_edge(edge[static_cast<std::size_t>(n)]), f, n, next);
      }
    }
  }

  const DenseBlock<std::int32_t>& block_;
  int nx_ = 0, ny_ = 0;
  std::array<std::int32_t, 8> label_{};
  std::array<int, 3> origin_{};
  std::unordered_map<std::uint64_t, int> edge_vertices_, face_points_;
  std::vector<Vec3> index_points_;  // block index space
  std::vector<std::array<int, 3>> triangles_;
  std::vector<int> region_, region2_;
};

std::string labels_text(const std::map<std::int32_t, std::size_t>& counts) {
  std::string text;
  for (const auto& [label, count] : counts) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text.empty() ? "none" : text;
}

}  // namespace

SurfaceMesh multi_label_surface(const Volume& volume, const MultiLabelParams& params, MultiLabelStats* stats) {
  if (volume.kind() != VolumeKind::labels)
    throw InputError("a surface of several labels needs a labels volume, not an image");
  const auto counts = volume.label_counts();
  std::vector<std::int32_t> selected = params.labels;
  if (selected.empty())
    for (const auto& [label, count] : counts) selected.push_back(label);
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
  if (selected.empty()) throw InputError("the volume holds no label");
  for (const std::int32_t label : selected) {
    if (label == 0) throw InputError("label 0 is the background, not a label");
    if (counts.find(label) == counts.end())
      throw InputError("label " + std::to_string(label) +
                       " is not in the volume (labels present: " + labels_text(counts) + ")");
  }

  // The stored voxels and one background voxel around them: every boundary
  // closes.
  DenseBlock<std::int32_t> block = read_label_block(volume, stored_bounds(volume).grown(1));
  if (selected.size() != counts.size())
    for (auto& v : block.values)
      if (v != 0 && !std::binary_search(selected.begin(), selected.end(), v)) v = 0;

  MultiLabelStats local;
  local.labels = selected;
  Builder builder(block);
  const int nx = block.box.size(0), ny = block.box.size(1), nz = block.box.size(2);
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) builder.cube(i, j, k, local);
  SurfaceMesh mesh = builder.take(volume.geometry());
  if (stats) *stats = std::move(local);
  return mesh;
}

}  // namespace core
