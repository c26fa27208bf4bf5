#include "libcore/surface/multi_label_surface.h"

#include <algorithm>
#include <array>
#include <climits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "libcore/errors.h"
#include "libcore/surface/junction_point.h"
#include "libcore/surface/marching_cubes_table.h"
#include "libcore/surface/self_intersections.h"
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
  Builder(const DenseBlock<std::int32_t>& block, const std::array<double, 3>& spacing)
      : block_(block), h_{std::abs(spacing[0]), std::abs(spacing[1]), std::abs(spacing[2])} {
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
      // Where a face holds each label on a diagonal, the two labels' own surfaces part (each
      // keeps its own corners apart): the table's case is the larger label's, up to a voxel's
      // half-diagonal from the other's; the faces' contours with inner points between the two
      // surfaces split the difference.
      if (has_ambiguous_face())
        junction_cube();
      else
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

  bool has_ambiguous_face() const {
    for (int axis = 0; axis < 3; ++axis) {
      const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
      for (int side = 0; side < 2; ++side) {
        const int c0 = side << axis;
        const std::int32_t l0 = label_[static_cast<std::size_t>(c0)],
                           l1 = label_[static_cast<std::size_t>(c0 | (1 << b))],
                           l2 = label_[static_cast<std::size_t>(c0 | (1 << b) | (1 << c))],
                           l3 = label_[static_cast<std::size_t>(c0 | (1 << c))];
        if (l0 == l2 && l1 == l3 && l0 != l1) return true;
      }
    }
    return false;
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

  // Millimetres from the cube's origin, and back.
  Vec3 to_mm(Vec3 p) const { return {p.x * h_.x, p.y * h_.y, p.z * h_.z}; }
  Vec3 from_mm(Vec3 p) const { return {p.x / h_.x, p.y / h_.y, p.z / h_.z}; }

  // How much a label's distance to its own surface counts where labels meet: the background's
  // surface is no tissue's, so its part of the gap may be thinner, but not nil (that would put a
  // meeting point on a lattice edge and fold its triangles flat).
  static double weight(std::int32_t label) { return label == 0 ? kBackgroundWeight : 1.0; }

  // A label's own marching-cubes triangles in this cube (its single-label surface there), in mm.
  // The background's is the surface of all labels together (inside = any label): where labels sit
  // on a face's diagonal with background on the other, it keeps the background joined, as the
  // faces' contours do.
  OwnSurface own_cube_surface(std::int32_t label) const {
    int index = 0;
    for (int c = 0; c < 8; ++c)
      if (label == 0 ? label_[static_cast<std::size_t>(c)] != 0 : label_[static_cast<std::size_t>(c)] == label)
        index |= 1 << c;
    const mc::CubeCase& cube_case = mc::cube_cases()[static_cast<std::size_t>(index)];
    OwnSurface own;
    own.weight = weight(label);
    for (int t = 0; t < cube_case.n_triangles; ++t) {
      std::array<Vec3, 3> triangle;
      for (int v = 0; v < 3; ++v) {
        const auto ends = mc::edge_corners(cube_case.edges[3 * t + v]);
        triangle[static_cast<std::size_t>(v)] = to_mm(0.5 * (corner_offset(ends[0]) + corner_offset(ends[1])));
      }
      own.triangles.push_back(triangle);
    }
    return own;
  }

  // The triangles of one junction cube before they are added: corners by local id (0..17 the
  // contour's points as in `Segment`, 18 and up the new inner points, `inner`), cube-local positions.
  struct CubeTriangles {
    std::vector<Vec3> inner;
    std::vector<std::array<int, 3>> corners;
    std::vector<std::array<std::int32_t, 2>> regions;  // region, region2
    bool failed = false;
  };

  // A point of the cube (a little inside it, so that no fan triangle is flat) nearest, in the
  // largest distance, to the own surfaces of `labels`; from `start`.
  // `gain`, when given, is how much nearer (mm, in the largest distance) the point is than the start.
  Vec3 inner_point(const std::vector<std::int32_t>& labels, Vec3 start, double* gain = nullptr) const {
    std::vector<OwnSurface> own;
    for (const std::int32_t label : labels) own.push_back(own_cube_surface(label));
    if (gain) {
      const Vec3 point = inner_point(labels, start);
      *gain = largest_distance(own, to_mm(start)) - largest_distance(own, to_mm(point));
      return point;
    }
    Vec3 lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
      (axis == 0 ? lo.x : axis == 1 ? lo.y : lo.z) = std::max(kInset, start[axis] - kReach);
      (axis == 0 ? hi.x : axis == 1 ? hi.y : hi.z) = std::min(1 - kInset, start[axis] + kReach);
    }
    return from_mm(minimax_point(own, to_mm(start), to_mm(lo), to_mm(hi)));
  }

  // The segment directed with `region2` (the smaller label) on its left seen from outside: a
  // triangle (p, q, inner point) then faces from region towards region2.
  static std::array<int, 2> directed(const Segment& s) {
    return std::min(s.left, s.right) == s.left ? std::array<int, 2>{s.p, s.q} : std::array<int, 2>{s.q, s.p};
  }

  static std::array<std::int32_t, 2> regions_of(const Segment& s) {
    return {std::max(s.left, s.right), std::min(s.left, s.right)};
  }

  // Each piece of the contour fanned from one inner point: the mean of its edge midpoints, or
  // (nearest) the point nearest to every label's own surface on the piece.
  CubeTriangles single_fans(const std::vector<Segment>& segments, const std::array<int, 18>& piece,
                            const std::array<Vec3, 18>& local, bool nearest) const {
    CubeTriangles out;
    std::array<int, 18> apex;
    apex.fill(-1);
    std::array<bool, 18> used{};
    for (const Segment& s : segments) used[static_cast<std::size_t>(s.p)] = used[static_cast<std::size_t>(s.q)] = true;
    for (const Segment& s : segments) {
      const int r = piece[static_cast<std::size_t>(s.p)];
      if (apex[static_cast<std::size_t>(r)] < 0) {
        Vec3 sum{};
        int count = 0;
        for (int e = 0; e < 12; ++e)
          if (used[static_cast<std::size_t>(e)] && piece[static_cast<std::size_t>(e)] == r) {
            sum = sum + local[static_cast<std::size_t>(e)];
            ++count;
          }
        std::vector<std::int32_t> labels;
        for (const Segment& t : segments)
          if (piece[static_cast<std::size_t>(t.p)] == r) labels.insert(labels.end(), {t.left, t.right});
        std::sort(labels.begin(), labels.end());
        labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
        const Vec3 mean = (1.0 / count) * sum;
        out.inner.push_back(nearest ? inner_point(labels, mean) : mean);
        apex[static_cast<std::size_t>(r)] = 17 + static_cast<int>(out.inner.size());
      }
      const auto d = directed(s);
      out.corners.push_back({d[0], d[1], apex[static_cast<std::size_t>(r)]});
      out.regions.push_back(regions_of(s));
    }
    return out;
  }

  // Where three labels meet on the cube's faces: the ways to join the meeting points in pairs by
  // junction curves inside the cube, each pair with the same three labels around both points,
  // shortest total length first (a triple on two faces has one way, on four three). Empty where
  // that is not so simple: a face with four labels, a point not between exactly three segments,
  // a triple on an odd number of faces or on six.
  std::vector<std::array<int, 18>> junction_pairings(const std::vector<Segment>& segments,
                                                     const std::array<Vec3, 18>& local) const {
    std::array<std::vector<std::int32_t>, 18> around;
    std::array<int, 18> n_segments{};
    for (const Segment& s : segments)
      for (const int point : {s.p, s.q})
        if (point >= 12) {
          ++n_segments[static_cast<std::size_t>(point)];
          around[static_cast<std::size_t>(point)].insert(around[static_cast<std::size_t>(point)].end(),
                                                         {s.left, s.right});
        }
    std::vector<std::pair<std::vector<std::int32_t>, int>> points;  // (its three labels, face point)
    for (int f = 12; f < 18; ++f) {
      auto& labels = around[static_cast<std::size_t>(f)];
      if (labels.empty()) continue;
      std::sort(labels.begin(), labels.end());
      labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
      if (labels.size() != 3 || n_segments[static_cast<std::size_t>(f)] != 3) return {};
      points.emplace_back(labels, f);
    }
    std::sort(points.begin(), points.end());
    std::vector<std::array<int, 18>> ways(1);
    ways[0].fill(-1);
    std::vector<double> lengths(1, 0.0);
    const auto length = [&](int f, int g) {
      return norm(to_mm(local[static_cast<std::size_t>(f)] - local[static_cast<std::size_t>(g)]));
    };
    for (std::size_t first = 0; first < points.size();) {
      std::size_t last = first;
      while (last < points.size() && points[last].first == points[first].first) ++last;
      std::vector<int> group;
      for (std::size_t n = first; n < last; ++n) group.push_back(points[n].second);
      first = last;
      std::vector<std::array<std::array<int, 2>, 2>> options;  // pairs of the group
      if (group.size() == 2) {
        options.push_back({{{group[0], group[1]}, {-1, -1}}});
      } else if (group.size() == 4) {
        options.push_back({{{group[0], group[1]}, {group[2], group[3]}}});
        options.push_back({{{group[0], group[2]}, {group[1], group[3]}}});
        options.push_back({{{group[0], group[3]}, {group[1], group[2]}}});
      } else {
        return {};
      }
      std::vector<std::array<int, 18>> next_ways;
      std::vector<double> next_lengths;
      for (std::size_t w = 0; w < ways.size(); ++w)
        for (const auto& option : options) {
          std::array<int, 18> way = ways[w];
          double total = lengths[w];
          for (const auto& pair : option) {
            if (pair[0] < 0) continue;
            way[static_cast<std::size_t>(pair[0])] = pair[1];
            way[static_cast<std::size_t>(pair[1])] = pair[0];
            total += length(pair[0], pair[1]);
          }
          next_ways.push_back(way);
          next_lengths.push_back(total);
        }
      ways = std::move(next_ways);
      lengths = std::move(next_lengths);
    }
    std::vector<std::size_t> order(ways.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return lengths[a] < lengths[b]; });
    std::vector<std::array<int, 18>> sorted;
    for (const std::size_t w : order) sorted.push_back(ways[w]);
    return sorted;
  }

  // Every interface of the cube its own patch, every junction curve its own: each pair of
  // meeting points (`partner`, from junction_pairings) is joined through one inner point nearest
  // to its three labels' own surfaces, and each pair of labels' boundary loop (its face segments
  // and the junction curves along it) is fanned from an inner point nearest to the two labels'
  // own surfaces. So a label far from another's corner keeps to its own surface, where one point
  // for all would sit between them. Fails (`failed`) where a pair's loop is not a cycle.
  // `lean`: an inner point that brings its labels less than kWorthwhile nearer their own surfaces
  // is left out (a junction curve straight between its face points, a patch triangulated from its
  // loop's first point), so that flat parts take no more triangles than they need.
  CubeTriangles patches(const std::vector<Segment>& segments, const std::array<Vec3, 18>& local,
                        const std::array<int, 18>& partner, bool lean) const {
    CubeTriangles out;
    const auto fail = [&out] {
      out.failed = true;
      return out;
    };
    std::array<int, 18> junction;  // per face point, the id of its curve's inner point
    junction.fill(-1);
    for (int f = 12; f < 18; ++f) {
      const int other = partner[static_cast<std::size_t>(f)];
      if (other < f) continue;
      std::vector<std::int32_t> labels;
      for (const Segment& s : segments)
        if (s.p == f || s.q == f) labels.insert(labels.end(), {s.left, s.right});
      std::sort(labels.begin(), labels.end());
      labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
      const Vec3 middle = 0.5 * (local[static_cast<std::size_t>(f)] + local[static_cast<std::size_t>(other)]);
      double gain = 0;
      const Vec3 point = inner_point(labels, middle, &gain);
      if (lean && gain < kWorthwhile) {
        junction[static_cast<std::size_t>(f)] = junction[static_cast<std::size_t>(other)] = kStraight;
        continue;
      }
      out.inner.push_back(point);
      junction[static_cast<std::size_t>(f)] = junction[static_cast<std::size_t>(other)] =
          17 + static_cast<int>(out.inner.size());
    }
    // Per pair of labels, its directed boundary edges: the segments, and at each meeting point
    // where the pair's segment ends, the junction curve on to the curve's other face point.
    std::vector<std::array<std::int32_t, 2>> pairs;
    for (const Segment& s : segments) pairs.push_back(regions_of(s));
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& pair : pairs) {
      std::vector<std::array<int, 2>> edges;
      for (const Segment& s : segments) {
        if (regions_of(s) != pair) continue;
        const auto d = directed(s);
        edges.push_back(d);
        if (d[1] >= 12) {
          const int f = d[1], j = junction[static_cast<std::size_t>(f)];
          if (j == kStraight) {
            edges.push_back({f, partner[static_cast<std::size_t>(f)]});
          } else {
            edges.push_back({f, j});
            edges.push_back({j, partner[static_cast<std::size_t>(f)]});
          }
        }
      }
      // The edges must form cycles: each point once as a start and once as an end.
      const std::size_t n_ids = 18 + out.inner.size();
      std::vector<int> next(n_ids, -1), ends(n_ids, 0);
      for (const auto& e : edges) {
        if (next[static_cast<std::size_t>(e[0])] >= 0) return fail();
        next[static_cast<std::size_t>(e[0])] = e[1];
        ++ends[static_cast<std::size_t>(e[1])];
      }
      for (std::size_t v = 0; v < n_ids; ++v)
        if ((next[v] >= 0) != (ends[v] == 1) || ends[v] > 1) return fail();
      std::vector<char> done(n_ids, 0);
      for (const auto& first : edges) {
        if (done[static_cast<std::size_t>(first[0])]) continue;
        std::vector<int> cycle;
        for (int v = first[0]; !done[static_cast<std::size_t>(v)]; v = next[static_cast<std::size_t>(v)]) {
          done[static_cast<std::size_t>(v)] = 1;
          cycle.push_back(v);
        }
        Vec3 mean{};
        for (const int v : cycle) mean = mean + position(out, local, v);
        double gain = 0;
        const Vec3 point = inner_point({pair[0], pair[1]}, (1.0 / static_cast<double>(cycle.size())) * mean, &gain);
        if (lean && gain < kWorthwhile) {
          for (std::size_t n = 1; n + 1 < cycle.size(); ++n) {
            out.corners.push_back({cycle[0], cycle[n], cycle[n + 1]});
            out.regions.push_back(pair);
          }
          continue;
        }
        out.inner.push_back(point);
        const int apex = 17 + static_cast<int>(out.inner.size());
        for (const int v : cycle) {
          out.corners.push_back({v, next[static_cast<std::size_t>(v)], apex});
          out.regions.push_back(pair);
        }
      }
    }
    return out;
  }

  static Vec3 position(const CubeTriangles& t, const std::array<Vec3, 18>& local, int id) {
    return id < 18 ? local[static_cast<std::size_t>(id)] : t.inner[static_cast<std::size_t>(id - 18)];
  }

  // No flat triangle and no two that cross. Triangles of different cubes meet only on the shared
  // faces' contours, which both cubes draw alike, so this keeps the whole surface free of
  // intersections.
  static bool is_embedded(const CubeTriangles& t, const std::array<Vec3, 18>& local) {
    std::vector<std::array<Vec3, 3>> corners;
    for (const auto& c : t.corners) {
      const std::array<Vec3, 3> p = {position(t, local, c[0]), position(t, local, c[1]), position(t, local, c[2])};
      if (squared_norm(cross(p[1] - p[0], p[2] - p[0])) < 1e-10) return false;
      corners.push_back(p);
    }
    for (std::size_t a = 0; a < corners.size(); ++a)
      for (std::size_t b = a + 1; b < corners.size(); ++b)
        if (triangles_intersect(corners[a], t.corners[a], corners[b], t.corners[b])) return false;
    return true;
  }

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

    // Each interface and junction curve its own patch; where they do not pair up simply, or the
    // patches would cross or fold, each piece of the contour fanned from one point nearest to its
    // labels' own surfaces; failing that, from the mean of its edge midpoints (a cone over the
    // piece from a point inside the convex cube).
    CubeTriangles triangles;
    triangles.failed = true;
    for (const auto& partner : junction_pairings(segments, local)) {
      triangles = patches(segments, local, partner, true);
      if (!triangles.failed && is_embedded(triangles, local)) break;
      triangles = patches(segments, local, partner, false);
      if (!triangles.failed && is_embedded(triangles, local)) break;
      triangles.failed = true;
    }
    if (triangles.failed) {
      std::array<int, 18> parent;
      std::iota(parent.begin(), parent.end(), 0);
      const auto find = [&parent](int x) {
        while (parent[static_cast<std::size_t>(x)] != x)
          x = parent[static_cast<std::size_t>(x)] =
              parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        return x;
      };
      for (const Segment& s : segments) parent[static_cast<std::size_t>(find(s.p))] = find(s.q);
      std::array<int, 18> piece;
      for (int x = 0; x < 18; ++x) piece[static_cast<std::size_t>(x)] = find(x);
      triangles = single_fans(segments, piece, local, true);
      if (!is_embedded(triangles, local)) triangles = single_fans(segments, piece, local, false);
    }
    std::vector<int> ids(vertex.begin(), vertex.end());
    for (const Vec3& p : triangles.inner) ids.push_back(new_point(cube_origin() + p));
    for (std::size_t t = 0; t < triangles.corners.size(); ++t) {
      const auto& c = triangles.corners[t];
      add_triangle(ids[static_cast<std::size_t>(c[0])], ids[static_cast<std::size_t>(c[1])],
                   ids[static_cast<std::size_t>(c[2])], triangles.regions[t][0], triangles.regions[t][1]);
    }
  }

  // Where three or four labels meet on a face: the point of the face (a little inside it) nearest,
  // in the largest distance, to every label's own marching-cubes contour on the face (which
  // depends on the face's corners only, so both cubes find the same point); from the mean of the
  // crossings.
  Vec3 face_point(int axis, int side, const std::array<std::int32_t, 4>& l, const std::array<int, 4>& edge,
                  const std::array<Vec3, 18>& local, Vec3 mean) const {
    std::array<std::int32_t, 4> labels = l;
    std::sort(labels.begin(), labels.end());
    std::vector<OwnSurface> own;
    for (int u = 0; u < 4; ++u) {
      const std::int32_t label = labels[static_cast<std::size_t>(u)];
      if (u > 0 && label == labels[static_cast<std::size_t>(u - 1)]) continue;
      OwnSurface contour;
      contour.weight = weight(label);
      std::array<bool, 4> in;
      int n_in = 0;
      for (int n = 0; n < 4; ++n) n_in += (in[static_cast<std::size_t>(n)] = l[static_cast<std::size_t>(n)] == label);
      const auto mid = [&](int n) {
        return to_mm(local[static_cast<std::size_t>(edge[static_cast<std::size_t>((n + 4) % 4)])]);
      };
      if (n_in == 2 && in[0] == in[2]) {
        // Two corners on a diagonal: each is cut off (marching cubes separates inside corners).
        for (int n = in[0] ? 0 : 1; n < 4; n += 2) contour.triangles.push_back({mid(n - 1), mid(n), mid(n)});
      } else {
        std::array<Vec3, 2> ends;
        int found = 0;
        for (int n = 0; n < 4; ++n)
          if (in[static_cast<std::size_t>(n)] != in[static_cast<std::size_t>((n + 1) % 4)])
            ends[static_cast<std::size_t>(found++)] = mid(n);
        contour.triangles.push_back({ends[0], ends[1], ends[1]});
      }
      own.push_back(contour);
    }
    Vec3 lo = to_mm({kInset, kInset, kInset}), hi = to_mm({1 - kInset, 1 - kInset, 1 - kInset});
    const double on_face = side == 1 ? (axis == 0 ? h_.x : axis == 1 ? h_.y : h_.z) : 0.0;
    (axis == 0 ? lo.x : axis == 1 ? lo.y : lo.z) = on_face;
    (axis == 0 ? hi.x : axis == 1 ? hi.y : hi.z) = on_face;
    return from_mm(minimax_point(own, to_mm(mean), lo, hi));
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
      local[static_cast<std::size_t>(f)] = face_point(axis, side, l, edge, local, (1.0 / crossings) * mean);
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

  static constexpr double kBackgroundWeight = 0.25;
  static constexpr double kWorthwhile = 0.05;  // mm
  static constexpr int kStraight = -2;         // a junction curve without an inner point
  static constexpr double kInset = 0.05;  // of a voxel: how far meeting points stay from a cube's sides
  // How far (of a voxel, per axis) an inner point may move from where it starts: each junction
  // curve and patch keeps to its own part of the cube, so they do not cross.
  static constexpr double kReach = 0.3;

  const DenseBlock<std::int32_t>& block_;
  Vec3 h_;  // voxel size, mm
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
  Builder builder(block, volume.geometry().spacing);
  const int nx = block.box.size(0), ny = block.box.size(1), nz = block.box.size(2);
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) builder.cube(i, j, k, local);
  SurfaceMesh mesh = builder.take(volume.geometry());
  if (stats) *stats = std::move(local);
  return mesh;
}

}  // namespace core
