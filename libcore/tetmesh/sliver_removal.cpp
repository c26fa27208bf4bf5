// Local sliver removal: the tets below a target angle, worst first, are replaced by the best of the
// edge removals and 2-3 flips around them, or their vertices are moved, or a vertex is inserted
// (after Klingner and Shewchuk, "Aggressive tetrahedral mesh improvement", 2007, kept to what a
// mesh bound to a labelled surface allows).

#include "libcore/tetmesh/sliver_removal.h"

#include "libcore/surface/closest_point.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>

#include "libcore/geometry/triangle_angle.h"
#include "libcore/tetmesh/tet_shape.h"
#include "libcore/util/parallel_for.h"
#include "libcore/util/seconds_since.h"

namespace core {

namespace {

constexpr double kDegrees = 180.0 / M_PI;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A change must gain at least this much (degrees): smaller gains are rounding noise and could cycle.
constexpr double kMinGain = 1e-6;
// Edge removal beyond this many tets around the edge is rare and its O(m^3) search not worth it.
constexpr int kMaxRing = 10;
// The shape smoothing's flips work on tets whose quality is below this (degrees). 35 rather than 45:
// the frog's brain and kidney kept their mean radius ratio (0.791 against 0.790) with half the
// tets tried, which were 2/3 of the first pass's time; below 30 the smoothing stalls at slivers it
// may not worsen (0.769 at 20).
constexpr double kShapeFlipBelow = 35;
// The quality of a tet that is inverted or flat, and of a refused position: below that of every
// positive tet, which is at least target + max_target - 180 >= -180 degrees. With an asymmetric
// range a positive cap's quality is below zero, so any value above -180 (-1 was used) made an
// inverted tet look better than a cap, and changes leaving one were taken.
constexpr double kRefused = -1000;

// Faces of a positive tet (a, b, c, d) by opposite vertex, turning so that their normal leaves the tet.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? (1 / n) * v : Vec3{};
}

using tet_shape::dihedral_cosines;

class Improver {
 public:
  Improver(std::vector<Vec3>& points, std::vector<std::array<int, 4>>& tets, std::vector<int>& subdomain,
           const SliverRemovalOptions& options)
      : points_(points),
        tets_(tets),
        subdomain_(subdomain),
        options_(options),
        has_max_target_(options.max_target < 180),
        is_symmetric_(options.target + options.max_target == 180),
        range_sum_(has_max_target_ ? options.target + options.max_target : kInfinity) {
    alive_.assign(tets_.size(), 1);
    quality_.resize(tets_.size());
    vertex_tets_.resize(points_.size());
    parallel_for(tets_.size(), options_.threads, [this](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t) quality_[t] = quality(tets_[t]);
    });
    for (std::size_t t = 0; t < tets_.size(); ++t)
      for (const int v : tets_[t]) vertex_tets_[static_cast<std::size_t>(v)].push_back(static_cast<int>(t));
    classify_vertices();
    moved_at_.assign(points_.size(), 0);
    star_changed_at_.assign(points_.size(), 0);
    settled_at_.assign(points_.size(), 0);
    if (options_.max_vertex_drift > 0) origin_ = points_;
  }

  SliverRemovalStats run() {
    SliverRemovalStats stats;
    measure(stats.min_before, stats.max_before, stats.below_before);
    const auto shape_start = std::chrono::steady_clock::now();
    for (int pass = 0; pass < options_.shape_passes; ++pass) {
      ++stats.shape_passes;
      if (smooth_shapes(stats) == 0) break;
    }
    stats.shape_seconds = seconds_since(shape_start);
    const auto removal_start = std::chrono::steady_clock::now();
    remove_below_target(stats);
    rescue_stuck_tets(stats);
    // Then the shape smoothing again (moves that raise the radius ratio and keep every tet in
    // range, so the smallest angle stays): the hill climbing and the edge removals for the worst
    // tets lower the tets around them (the frog's blood: mean alpha 0.774 after the shape passes,
    // 0.770 after the removal, 0.775 after two more passes), and the moved vertices unlock tets the
    // removal left below the target, which it then tries again (the nerve's second seed: one tet at
    // 29.95 degrees, then none).
    if (options_.shape_passes > 0)
      for (int pass = 0; pass < options_.polish_passes; ++pass) {
        ++stats.shape_passes;
        if (smooth_shapes(stats) == 0) break;
      }
    if (count_below() > 0) {
      remove_below_target(stats);
      rescue_stuck_tets(stats);
    }
    compact();
    measure(stats.min_after, stats.max_after, stats.below_after);
    stats.removal_seconds = seconds_since(removal_start);
    return stats;
  }

  std::size_t count_below() const {
    std::size_t n = 0;
    for (std::size_t t = 0; t < tets_.size(); ++t) n += alive_[t] && quality_[t] < options_.target;
    return n;
  }

  // Passes over the tets below the target, worst first: the best topological change, else moves
  // of their corners, else a new vertex; until a pass changes nothing.
  void remove_below_target(SliverRemovalStats& stats) {
    for (int pass = 0; pass < options_.max_passes; ++pass) {
      std::vector<int> bad;
      for (std::size_t t = 0; t < tets_.size(); ++t)
        if (alive_[t] && quality_[t] < options_.target) bad.push_back(static_cast<int>(t));
      if (bad.empty()) break;
      std::sort(bad.begin(), bad.end(), [this](int a, int b) {
        return quality_[static_cast<std::size_t>(a)] != quality_[static_cast<std::size_t>(b)]
                   ? quality_[static_cast<std::size_t>(a)] < quality_[static_cast<std::size_t>(b)]
                   : a < b;
      });
      ++stats.passes;
      bool is_changed = false;
      for (const int t : bad) {
        if (!alive_[static_cast<std::size_t>(t)] || quality_[static_cast<std::size_t>(t)] >= options_.target) continue;
        if (improve_topology(t, stats)) {
          is_changed = true;
          continue;
        }
        const std::array<int, 4> corners = tets_[static_cast<std::size_t>(t)];
        for (const int v : corners) {
          if (!alive_[static_cast<std::size_t>(t)] || quality_[static_cast<std::size_t>(t)] >= options_.target) break;
          if (smooth_vertex(v, stats)) is_changed = true;
        }
        if (alive_[static_cast<std::size_t>(t)] && quality_[static_cast<std::size_t>(t)] < options_.target &&
            insert_vertex(t, stats))
          is_changed = true;
      }
      if (!is_changed) break;
    }
  }

  // Tets the passes left below the target: the vertices around their corners move first (hill
  // climbing on their own worst tets), which changes the tets that held the corners back, then the
  // tet is worked on again. Only when such tets are left, so a mesh that reached the target is the
  // same; a try that would otherwise be repeated from CGAL's refinement is often saved (the frog's
  // kidney and retina were one tet short of 30 degrees on one seed each).
  void rescue_stuck_tets(SliverRemovalStats& stats) {
    for (int round = 0; round < 2; ++round) {
      std::vector<int> stuck;
      for (std::size_t t = 0; t < tets_.size(); ++t)
        if (alive_[t] && quality_[t] < options_.target) stuck.push_back(static_cast<int>(t));
      if (stuck.empty()) return;
      for (const int t : stuck) {
        if (!alive_[static_cast<std::size_t>(t)] || quality_[static_cast<std::size_t>(t)] >= options_.target) continue;
        const std::array<int, 4> corners = tets_[static_cast<std::size_t>(t)];
        std::vector<int> around;
        for (const int v : corners)
          for (const int u : vertex_tets_[static_cast<std::size_t>(v)])
            for (const int w : tets_[static_cast<std::size_t>(u)])
              if (!has(corners, w)) around.push_back(w);
        std::sort(around.begin(), around.end());
        around.erase(std::unique(around.begin(), around.end()), around.end());
        for (const int w : around) smooth_vertex(w, stats);
        if (!alive_[static_cast<std::size_t>(t)] || improve_topology(t, stats)) continue;
        for (const int v : corners) {
          if (!alive_[static_cast<std::size_t>(t)] || quality_[static_cast<std::size_t>(t)] >= options_.target) break;
          smooth_vertex(v, stats);
        }
        if (alive_[static_cast<std::size_t>(t)] && quality_[static_cast<std::size_t>(t)] < options_.target)
          insert_vertex(t, stats);
      }
    }
  }

  std::vector<BoundaryTriangle> boundary() const {
    std::vector<BoundaryTriangle> out;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (face_alive_[f]) out.push_back({faces_[f], face_sides_[f][0], face_sides_[f][1]});
    return out;
  }

 private:
  enum class Kind : std::uint8_t { free, sliding, fixed };

  // A replacement of some tets by others filling the same region.
  struct Change {
    double old_min = kInfinity, new_min = -kInfinity;
    std::vector<int> removed;
    std::vector<std::array<int, 4>> added;
    // A boundary flip: these boundary triangles give way to the new ones (outward, outside = 0).
    std::vector<int> removed_faces;
    std::vector<std::array<int, 3>> added_faces;
    std::array<int, 2> added_face_sides{0, 0};  // (larger, smaller) subdomain of the added faces
    // A deleted wedge tet's interface faces (face, subdomain beyond it): each becomes a boundary
    // face of the subdomain beyond (plan_boundary_flip).
    std::vector<std::array<int, 2>> exposed_faces;
    std::vector<int> added_subdomain;            // per added tet
    std::array<int, 4> touched{-1, -1, -1, -1};  // vertices whose boundary fan changes
    bool is_edge = false;                        // an edge removal, else a 2-3 flip
  };

  // The tet's distance from the wanted range of dihedral angles, as an angle (see
  // SliverRemovalOptions::max_target); kRefused when it is inverted or flat.
  double quality(const std::array<int, 4>& t, int moved = -1, const Vec3& at = {}) const {
    Vec3 p[4];
    for (int i = 0; i < 4; ++i)
      p[i] = t[static_cast<std::size_t>(i)] == moved
                 ? at
                 : points_[static_cast<std::size_t>(t[static_cast<std::size_t>(i)])];
    double largest = 0, smallest = 0;
    if (!dihedral_cosines(p[0], p[1], p[2], p[3], largest, smallest)) return kRefused;
    return quality_of_cosines(largest, smallest);
  }

  // The quality of a positive tet from the cosines of its smallest and largest dihedral angles.
  double quality_of_cosines(double largest, double smallest) const {
    if (!has_max_target_) return std::acos(std::min(largest, 1.0)) * kDegrees;
    // min(smallest angle, 180 - largest) = acos of the largest |cosine|: one acos.
    if (is_symmetric_) return std::acos(std::min(std::max(largest, -smallest), 1.0)) * kDegrees;
    const double min_angle = std::acos(std::min(largest, 1.0)) * kDegrees;
    const double max_angle = std::acos(std::max(smallest, -1.0)) * kDegrees;
    return std::min(min_angle, options_.target + options_.max_target - max_angle);
  }

  static bool has(const std::array<int, 4>& t, int v) { return t[0] == v || t[1] == v || t[2] == v || t[3] == v; }

  // The true smallest and largest dihedral angles (not the quality), and the tets outside the range.
  // Shared by the threads: the smallest, the largest and a count are the same in any order.
  void measure(double& smallest, double& largest, std::size_t& below) const {
    smallest = kInfinity;
    largest = 0;
    below = 0;
    std::mutex merge;
    parallel_for(tets_.size(), options_.threads, [&](std::size_t begin, std::size_t end) {
      double lo = kInfinity, hi = 0;
      std::size_t n = 0;
      for (std::size_t t = begin; t < end; ++t) {
        if (!alive_[t]) continue;
        const auto& q = tets_[t];
        const DihedralRange r = dihedral_range(point(q[0]), point(q[1]), point(q[2]), point(q[3]));
        lo = std::min(lo, r.min < 0 ? 0.0 : r.min);
        hi = std::max(hi, r.min < 0 ? 180.0 : r.max);
        if (quality_[t] < options_.target) ++n;
      }
      const std::lock_guard<std::mutex> lock(merge);
      smallest = std::min(smallest, lo);
      largest = std::max(largest, hi);
      below += n;
    });
    if (smallest == kInfinity) smallest = 0;
  }

  // One face of the mesh, used by uses[i, j) (its tets, ascending), v its smallest corner: a
  // boundary or interface triangle is added, the corners of a face of more than two tets are fixed.
  template <class Uses>
  void classify_face(int v, const Uses& uses, std::size_t i, std::size_t j) {
    if (j - i > 2) {  // not a manifold: nothing there moves
      for (const int w : {v, uses[i].rest[0], uses[i].rest[1]}) kind_[static_cast<std::size_t>(w)] = Kind::fixed;
      return;
    }
    int hi = subdomain_[static_cast<std::size_t>(uses[i].tet)], lo = 0;
    std::size_t from = i;
    if (j - i == 2) {
      const int s1 = subdomain_[static_cast<std::size_t>(uses[i + 1].tet)];
      if (s1 == hi) return;  // inside a subdomain
      if (s1 > hi)
        lo = hi, hi = s1, from = i + 1;
      else
        lo = s1;
    }
    const auto& q = tets_[static_cast<std::size_t>(uses[from].tet)];
    const int f = uses[from].face;
    const std::array<int, 3> tri{q[static_cast<std::size_t>(kFace[f][0])], q[static_cast<std::size_t>(kFace[f][1])],
                                 q[static_cast<std::size_t>(kFace[f][2])]};
    add_face(tri, hi, lo);
    for (const int w : tri) {
      auto& p = patch_[static_cast<std::size_t>(w)];
      if (p[0] < 0)
        p = {hi, lo};
      else if (p[0] != hi || p[1] != lo)
        kind_[static_cast<std::size_t>(w)] = Kind::fixed;
    }
  }

  // Boundary and interface triangles (a face of one tet, or of two tets of different subdomains),
  // turned so that their normal leaves the larger subdomain of the two sides; a vertex on them moves
  // along them only if they all separate the same two subdomains and form one fan around it.
  void classify_vertices() {
    // The uses of each face, found at its smallest corner: for each vertex v in turn, the faces of
    // its tets whose smallest corner is v, sorted by their other two corners. That visits the faces
    // in the order of their sorted corners, as one sort of all 4n uses would (10M on the whole frog,
    // most of the setup's time), in small sorts of a vertex's tets.
    struct FaceUse {
      std::array<int, 2> rest;  // the face's other two corners, ascending
      int tet, face;
    };
    std::vector<FaceUse> uses;
    kind_.assign(points_.size(), Kind::free);
    patch_.assign(points_.size(), {-1, -1});
    vertex_faces_.resize(points_.size());
    for (std::size_t v = 0; v < points_.size(); ++v) {
      uses.clear();
      for (const int t : vertex_tets_[v])
        for (int f = 0; f < 4; ++f) {
          const auto& q = tets_[static_cast<std::size_t>(t)];
          if (q[static_cast<std::size_t>(f)] == static_cast<int>(v)) continue;  // the face without v
          std::array<int, 3> key;
          for (int i = 0; i < 3; ++i) key[static_cast<std::size_t>(i)] = q[static_cast<std::size_t>(kFace[f][i])];
          std::sort(key.begin(), key.end());
          if (key[0] == static_cast<int>(v)) uses.push_back({{key[1], key[2]}, t, f});
        }
      std::sort(uses.begin(), uses.end(),
                [](const FaceUse& a, const FaceUse& b) { return a.rest != b.rest ? a.rest < b.rest : a.tet < b.tet; });
      for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i + 1;
        while (j < uses.size() && uses[j].rest == uses[i].rest) ++j;
        classify_face(static_cast<int>(v), uses, i, j);
        i = j;
      }
    }
    facet_floor_.assign(points_.size(), 0);
    for (std::size_t v = 0; v < points_.size(); ++v) {
      if (vertex_faces_[v].empty() || kind_[v] == Kind::fixed) continue;
      reclassify(static_cast<int>(v));
      double smallest = kInfinity;
      for (const int f : vertex_faces_[v]) {
        const auto& tri = faces_[static_cast<std::size_t>(f)];
        smallest = std::min(smallest, smallest_triangle_angle(points_[static_cast<std::size_t>(tri[0])],
                                                              points_[static_cast<std::size_t>(tri[1])],
                                                              points_[static_cast<std::size_t>(tri[2])]));
      }
      facet_floor_[v] = std::min(smallest, options_.min_facet_angle);
    }
  }

  void add_face(const std::array<int, 3>& tri, int hi, int lo) {
    const int face = static_cast<int>(faces_.size());
    faces_.push_back(tri);
    face_sides_.push_back({hi, lo});
    face_alive_.push_back(1);
    face_normal_.push_back(
        unit(cross(points_[static_cast<std::size_t>(tri[1])] - points_[static_cast<std::size_t>(tri[0])],
                   points_[static_cast<std::size_t>(tri[2])] - points_[static_cast<std::size_t>(tri[0])])));
    for (const int v : tri) vertex_faces_[static_cast<std::size_t>(v)].push_back(face);
  }

  void remove_face(int face) {
    face_alive_[static_cast<std::size_t>(face)] = 0;
    for (const int v : faces_[static_cast<std::size_t>(face)]) {
      auto& list = vertex_faces_[static_cast<std::size_t>(v)];
      list.erase(std::find(list.begin(), list.end(), face));
    }
  }

  // A vertex on one patch slides along it where the patch is a smooth disc around it.
  void reclassify(int v) {
    kind_[static_cast<std::size_t>(v)] =
        options_.subdomain_at && is_single_fan(v) && is_smooth(v) ? Kind::sliding : Kind::fixed;
  }

  // No crease or corner at the vertex: no two of its triangles' normals are more than the crease
  // angle apart (moving along a crease would round it off).
  bool is_smooth(int v) const {
    const double bound = std::cos(options_.crease_angle / kDegrees);
    const auto& faces = vertex_faces_[static_cast<std::size_t>(v)];
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (std::size_t j = i + 1; j < faces.size(); ++j)
        if (dot(face_normal_[static_cast<std::size_t>(faces[i])], face_normal_[static_cast<std::size_t>(faces[j])]) <
            bound)
          return false;
    return true;
  }

  // The vertex's triangles turn once around it: its link is one cycle.
  bool is_single_fan(int v) const {
    std::vector<std::pair<int, int>> next;  // (from, to) around v
    if (vertex_faces_[static_cast<std::size_t>(v)].empty()) return false;
    for (const int f : vertex_faces_[static_cast<std::size_t>(v)]) {
      const auto& t = faces_[static_cast<std::size_t>(f)];
      const int at = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      next.emplace_back(t[static_cast<std::size_t>((at + 1) % 3)], t[static_cast<std::size_t>((at + 2) % 3)]);
    }
    std::sort(next.begin(), next.end());
    for (std::size_t k = 1; k < next.size(); ++k)
      if (next[k].first == next[k - 1].first) return false;
    int at = next.front().first;
    for (std::size_t steps = 0; steps < next.size(); ++steps) {
      const auto it = std::lower_bound(next.begin(), next.end(), std::make_pair(at, std::numeric_limits<int>::min()));
      if (it == next.end() || it->first != at) return false;
      at = it->second;
      if (at == next.front().first) return steps + 1 == next.size();
    }
    return false;
  }

  // --- topological changes ---

  bool improve_topology(int t, SliverRemovalStats& stats, bool is_interior_only = false) {
    Change best = best_topology_change(t, is_interior_only);
    if (best.removed.empty()) return false;
    take(best, stats);
    return true;
  }

  // Of the removals of t's six edges and the flips of its four faces, the one whose new tets are
  // best (a deletion leaves none: its smallest angle counts as infinite); first found on ties. None
  // (nothing removed) when none gains. Reads only the tets at t's corners and their points.
  Change best_topology_change(int t, bool is_interior_only) const {
    Change best;
    const std::array<int, 4> q = tets_[static_cast<std::size_t>(t)];
    for (const auto& e : kEdge) {
      Change c =
          plan_edge_removal(q[static_cast<std::size_t>(e[0])], q[static_cast<std::size_t>(e[1])], t, is_interior_only);
      if (c.new_min > c.old_min + kMinGain && c.new_min > best.new_min) best = std::move(c), best.is_edge = true;
    }
    for (int f = 0; f < 4; ++f) {
      Change c = plan_face_flip(t, f);
      if (c.new_min > c.old_min + kMinGain && c.new_min > best.new_min) best = std::move(c), best.is_edge = false;
    }
    return best;
  }

  void take(const Change& c, SliverRemovalStats& stats) {
    apply(c);
    if (c.added_faces.empty() && c.exposed_faces.empty())
      ++(c.is_edge ? stats.edge_removals : stats.face_flips);
    else
      ++(c.added_face_sides[1] == 0 ? stats.boundary_flips : stats.interface_flips);
  }

  // The interior flips of the shape smoothing on `poor` (worst first), each taken when it raises
  // the smallest quality of the tets it replaces and both are below `below`; returns the flips.
  // The threads plan them in batches from the mesh as it is (best_topology_change), then the plans
  // are taken in order; a plan is the one the tet would get at its turn as long as no tet at its
  // corners has changed since, else it is made again then. Same flips as one by one, for any count.
  std::size_t flip_poor_tets(const std::vector<int>& poor, double below, SliverRemovalStats& stats) {
    std::size_t flips = 0;
    auto is_poor = [&](int t) {
      return alive_[static_cast<std::size_t>(t)] && quality_[static_cast<std::size_t>(t)] < below;
    };
    if (options_.threads <= 1) {
      for (const int t : poor)
        if (is_poor(t) && improve_topology(t, stats, /*is_interior_only=*/true)) ++flips;
      return flips;
    }
    // A batch's flips stale the plans of the poor tets around them: batches of one poor tet per 256
    // tets of the mesh keep most plans fresh (on the frog's kidney 95%, against half with 4096).
    const std::size_t batch = std::clamp<std::size_t>(tets_.size() / 256, 64, 16384);
    std::vector<Change> plans;
    for (std::size_t start = 0; start < poor.size(); start += batch) {
      const std::size_t end = std::min(poor.size(), start + batch);
      const std::uint32_t planned_at = ++clock_;
      plans.assign(end - start, Change{});
      parallel_for(end - start, options_.threads, 16, [&](std::size_t begin, std::size_t stop) {
        for (std::size_t k = begin; k < stop; ++k)
          if (is_poor(poor[start + k])) plans[k] = best_topology_change(poor[start + k], /*is_interior_only=*/true);
      });
      for (std::size_t k = start; k < end; ++k) {
        const int t = poor[k];
        if (!is_poor(t)) continue;
        bool is_fresh = true;
        for (const int v : tets_[static_cast<std::size_t>(t)])
          is_fresh = is_fresh && star_changed_at_[static_cast<std::size_t>(v)] < planned_at;
        const Change c = is_fresh ? std::move(plans[k - start]) : best_topology_change(t, /*is_interior_only=*/true);
        if (c.removed.empty()) continue;
        take(c, stats);
        ++flips;
      }
    }
    return flips;
  }

  // Shewchuk's edge removal: the ring of vertices around an interior edge (a, b) is triangulated so
  // that the smallest angle of the tets joining each triangle to a and to b is largest (dynamic
  // programming over the polygon's sub-chains).
  Change plan_edge_removal(int a, int b, int focus, bool is_interior_only = false) const {
    Change c;
    std::vector<int> around;
    for (const int t : vertex_tets_[static_cast<std::size_t>(a)])
      if (has(tets_[static_cast<std::size_t>(t)], b)) around.push_back(t);
    if (around.empty() || static_cast<int>(around.size()) > kMaxRing) return {};
    const int s = subdomain_[static_cast<std::size_t>(around[0])];
    int other = s;  // a second subdomain around the edge: the edge lies on an interface
    for (const int t : around) {
      const int st = subdomain_[static_cast<std::size_t>(t)];
      if (st == s) continue;
      if (other != s && st != other) return {};  // three subdomains meet at the edge
      other = st;
    }
    const bool is_interface = other != s;
    if (is_interface && (is_interior_only || !(options_.max_surface_distance > 0 && options_.subdomain_at))) return {};
    // Around the edge, each tet (a, b, x, y) (turned to keep its orientation) links x to y.
    struct Link {
      int from, to, tet;
    };
    std::vector<Link> link;
    for (const int t : around) {
      const auto& q = tets_[static_cast<std::size_t>(t)];
      int at_a = 0, at_b = 0;
      for (int i = 0; i < 4; ++i) {
        if (q[static_cast<std::size_t>(i)] == a) at_a = i;
        if (q[static_cast<std::size_t>(i)] == b) at_b = i;
      }
      int rest[2], n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != at_a && i != at_b) rest[n++] = i;
      const int order[4] = {at_a, at_b, rest[0], rest[1]};
      int inversions = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) inversions += order[i] > order[j];
      int x = q[static_cast<std::size_t>(rest[0])], y = q[static_cast<std::size_t>(rest[1])];
      if (inversions % 2 != 0) std::swap(x, y);
      link.push_back({x, y, t});
    }
    std::sort(link.begin(), link.end(), [](const Link& l, const Link& r) { return l.from < r.from; });
    for (std::size_t k = 1; k < link.size(); ++k)
      if (link[k].from == link[k - 1].from) return {};
    auto next = [&link](int from) -> const Link* {
      const auto it = std::lower_bound(link.begin(), link.end(), from, [](const Link& l, int v) { return l.from < v; });
      return it != link.end() && it->from == from ? &*it : nullptr;
    };
    // Closed ring: every vertex starts a link. Open (an edge of the outer boundary): a chain starts
    // at a vertex no link ends at; where two parts of the boundary touch along the edge there are
    // several chains, and the one holding `focus` is taken.
    std::vector<int> ends;
    for (const auto& l : link) ends.push_back(l.to);
    std::sort(ends.begin(), ends.end());
    std::vector<int> starts;
    for (const auto& l : link)
      if (!std::binary_search(ends.begin(), ends.end(), l.from)) starts.push_back(l.from);
    const bool is_open = !starts.empty();
    if (is_open && is_interior_only) return {};
    if (is_open ? !(options_.max_surface_distance > 0) || is_interface : around.size() < 3) return {};
    std::vector<int> ring;
    for (const int start : is_open ? starts : std::vector<int>{link.front().from}) {
      ring = {start};
      c.removed.clear();
      for (const Link* l = next(start); l != nullptr && c.removed.size() < around.size(); l = next(l->to)) {
        c.removed.push_back(l->tet);
        if (l->to == start) break;
        ring.push_back(l->to);
      }
      if (!is_open || std::find(c.removed.begin(), c.removed.end(), focus) != c.removed.end()) break;
    }
    if (std::find(c.removed.begin(), c.removed.end(), focus) == c.removed.end()) return {};
    if (!is_open && c.removed.size() != around.size()) return {};
    const int m = static_cast<int>(c.removed.size());
    if (static_cast<int>(ring.size()) != (is_open ? m + 1 : m)) return {};
    for (const int t : c.removed) c.old_min = std::min(c.old_min, quality_[static_cast<std::size_t>(t)]);
    if (is_interface) return plan_interface_flip(a, b, ring, std::move(c));
    if (is_open && !plan_boundary_flip(a, b, ring.front(), ring.back(), s, 0, c)) return {};
    c.new_min = triangulate_ring(a, b, ring, s, c);
    if (!(c.new_min > c.old_min + kMinGain)) return c;
    if (is_open) {
      // Only a loss of the thin tet (a, b, r0, rn) between the old and new boundary triangles: a
      // gain would reach outside, where other parts of the mesh may lie.
      double old_volume = 0, new_volume = 0;
      for (const int t : c.removed) old_volume += volume(tets_[static_cast<std::size_t>(t)]);
      for (const auto& q : c.added) new_volume += volume(q);
      if (!(new_volume < old_volume)) c.new_min = -kInfinity;
    }
    return c;
  }

  // Shewchuk's triangulation of the polygon `ring` (closed by the edge from its last vertex to its
  // first) whose tets to a and to b have the largest smallest angle, by dynamic programming over
  // its sub-chains. Adds them to c with subdomain s; returns that angle (+inf for two vertices).
  double triangulate_ring(int a, int b, const std::vector<int>& ring, int s, Change& c) const {
    const int n = static_cast<int>(ring.size());
    // Triangle (i, k, j) of the ring, i < k < j, turns as the ring does: (i, j, k, a) and
    // (i, k, j, b) are positive.
    auto triangle_quality = [&](int i, int k, int j) {
      const int ri = ring[static_cast<std::size_t>(i)], rk = ring[static_cast<std::size_t>(k)],
                rj = ring[static_cast<std::size_t>(j)];
      return std::min(quality({ri, rj, rk, a}), quality({ri, rk, rj, b}));
    };
    const auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
    std::vector<double> best(static_cast<std::size_t>(n * n), kInfinity);
    std::vector<int> choice(static_cast<std::size_t>(n * n), -1);
    for (int length = 2; length < n; ++length)
      for (int i = 0; i + length < n; ++i) {
        const int j = i + length;
        double value = -kInfinity;
        for (int k = i + 1; k < j; ++k) {
          double v = std::min(best[at(i, k)], best[at(k, j)]);
          if (v <= value) continue;
          v = std::min(v, triangle_quality(i, k, j));
          if (v > value) value = v, choice[at(i, j)] = k;
        }
        best[at(i, j)] = value;
      }
    const double result = n >= 2 ? best[at(0, n - 1)] : -kInfinity;
    if (!(result > c.old_min + kMinGain)) return result;
    std::vector<std::pair<int, int>> chains{{0, n - 1}};
    while (!chains.empty()) {
      const auto [i, j] = chains.back();
      chains.pop_back();
      if (j - i < 2) continue;
      const int k = choice[at(i, j)];
      const int ri = ring[static_cast<std::size_t>(i)], rk = ring[static_cast<std::size_t>(k)],
                rj = ring[static_cast<std::size_t>(j)];
      c.added.push_back({ri, rj, rk, a});
      c.added.push_back({ri, rk, rj, b});
      c.added_subdomain.push_back(s);
      c.added_subdomain.push_back(s);
      chains.emplace_back(i, k);
      chains.emplace_back(k, j);
    }
    return result;
  }

  // An edge on the interface of two subdomains: its closed ring splits into two arcs, one per
  // subdomain. Each arc's polygon (closed by the chord between the arc's ends) is triangulated on
  // its own, so the interface now runs along the chord: the thin tet (a, b, end, end) changes sides.
  // The union of the tets is the same; only the interface moves, within the surface distance.
  Change plan_interface_flip(int a, int b, std::vector<int> ring, Change c) const {
    const int m = static_cast<int>(ring.size());
    auto sub = [&](int i) {
      return subdomain_[static_cast<std::size_t>(c.removed[static_cast<std::size_t>((i % m + m) % m)])];
    };
    std::vector<int> changes;
    for (int i = 0; i < m; ++i)
      if (sub(i) != sub(i - 1)) changes.push_back(i);
    if (changes.size() != 2) return {};  // the subdomains alternate around the edge
    std::rotate(ring.begin(), ring.begin() + changes[0], ring.end());
    std::rotate(c.removed.begin(), c.removed.begin() + changes[0], c.removed.end());
    const int q = changes[1] - changes[0];
    const int first = subdomain_[static_cast<std::size_t>(c.removed.front())];
    const int second = subdomain_[static_cast<std::size_t>(c.removed[static_cast<std::size_t>(q)])];
    const std::vector<int> arc1(ring.begin(), ring.begin() + q + 1);
    std::vector<int> arc2(ring.begin() + q, ring.end());
    arc2.push_back(ring.front());
    if (!plan_boundary_flip(a, b, arc1.front(), arc1.back(), first, second, c)) return {};
    c.new_min = std::min(triangulate_ring(a, b, arc1, first, c), triangulate_ring(a, b, arc2, second, c));
    return c;
  }

  double volume(const std::array<int, 4>& q) const {
    const Vec3 p0 = points_[static_cast<std::size_t>(q[0])];
    return dot(cross(points_[static_cast<std::size_t>(q[1])] - p0, points_[static_cast<std::size_t>(q[2])] - p0),
               points_[static_cast<std::size_t>(q[3])] - p0) /
           6;
  }

  // The boundary side of removing an edge (a, b) of the boundary or of an interface: the part of its
  // ring in subdomain `inner` runs from r0 to rn (`outer` beyond, 0 = outside), and the triangles
  // (a, b, r0) and (b, a, rn) give way to (a, r0, rn) and (r0, b, rn), which must be new, well
  // shaped, and close to the patch between the two subdomains.
  bool plan_boundary_flip(int a, int b, int r0, int rn, int inner, int outer, Change& c) const {
    // The chord r0-rn is a ring edge when they are neighbours on the ring; otherwise it is new and
    // must not exist elsewhere.
    const bool is_ring_edge = std::any_of(c.removed.begin(), c.removed.end(), [&](int t) {
      return has(tets_[static_cast<std::size_t>(t)], r0) && has(tets_[static_cast<std::size_t>(t)], rn);
    });
    if (!is_ring_edge)
      for (const int t : vertex_tets_[static_cast<std::size_t>(r0)])
        if (has(tets_[static_cast<std::size_t>(t)], rn)) return false;
    const int hi = std::max(inner, outer), lo = std::min(inner, outer);
    double old_smallest = kInfinity;
    for (const int r : {r0, rn}) {
      std::array<int, 3> want{a, b, r};
      std::sort(want.begin(), want.end());
      for (const int f : vertex_faces_[static_cast<std::size_t>(a)]) {
        std::array<int, 3> tri = faces_[static_cast<std::size_t>(f)];
        std::sort(tri.begin(), tri.end());
        if (tri != want) continue;
        if (face_sides_[static_cast<std::size_t>(f)] != std::array<int, 2>{hi, lo}) return false;
        c.removed_faces.push_back(f);
        const auto& corners = faces_[static_cast<std::size_t>(f)];
        old_smallest =
            std::min(old_smallest, smallest_triangle_angle(point(corners[0]), point(corners[1]), point(corners[2])));
      }
    }
    if (c.removed_faces.size() != 2) return false;
    // Turned out of `inner`; the faces are kept out of the larger subdomain.
    c.added_faces = {{a, r0, rn}, {r0, b, rn}};
    if (inner < outer)
      for (auto& tri : c.added_faces) std::swap(tri[1], tri[2]);
    c.added_face_sides = {hi, lo};
    const double floor = std::min(old_smallest, options_.min_facet_angle);
    std::vector<std::array<int, 3>> added;
    for (const auto& tri : c.added_faces) {
      const int existing = find_face(tri);
      int beyond = -1;  // the subdomain an exposed interface face leaves
      if (existing >= 0) {
        // Already a boundary or interface face: only a wedge, a lone tet between the outer
        // boundary and another subdomain, may go, its face towards that subdomain becoming part of
        // the outer boundary. Such tets are left where patches meet, whose vertices never move (the
        // whole frog's last tets below 20 degrees were tips of one label between another and the
        // outside).
        const auto& sides = face_sides_[static_cast<std::size_t>(existing)];
        const bool is_wedge_face =
            c.removed.size() == 1 && outer == 0 && sides[1] != 0 && (sides[0] == inner || sides[1] == inner);
        if (!is_wedge_face) return false;
        beyond = sides[0] == inner ? sides[1] : sides[0];
      }
      const Vec3 p0 = point(tri[0]), p1 = point(tri[1]), p2 = point(tri[2]);
      if (smallest_triangle_angle(p0, p1, p2) < floor) return false;
      if (beyond < 0) {
        if (!is_near_patch(p0, p1, p2, hi, lo)) return false;
        added.push_back(tri);
        continue;
      }
      // The wedge goes only where the labelling puts its centroid outside: the mesh then follows
      // the labels more closely without it.
      const auto& q = tets_[static_cast<std::size_t>(c.removed[0])];
      const Vec3 centre = 0.25 * (point(q[0]) + point(q[1]) + point(q[2]) + point(q[3]));
      if (options_.subdomain_at(centre) != 0) return false;
      c.exposed_faces.push_back({existing, beyond});
    }
    c.added_faces = std::move(added);
    c.touched = {a, b, r0, rn};
    return true;
  }

  // The boundary or interface face with these corners (any order), -1 if none.
  int find_face(const std::array<int, 3>& tri) const {
    std::array<int, 3> want = tri;
    std::sort(want.begin(), want.end());
    for (const int f : vertex_faces_[static_cast<std::size_t>(tri[0])]) {
      std::array<int, 3> x = faces_[static_cast<std::size_t>(f)];
      std::sort(x.begin(), x.end());
      if (x == want) return f;
    }
    return -1;
  }

  const Vec3& point(int v) const { return points_[static_cast<std::size_t>(v)]; }

  // Whether triangle (p0, p1, p2), its normal leaving subdomain hi towards lo, has its centroid
  // within max_surface_distance of the patch between them along that normal.
  bool is_near_patch(const Vec3& p0, const Vec3& p1, const Vec3& p2, int hi, int lo) const {
    const Vec3 centroid = (1.0 / 3) * (p0 + p1 + p2), normal = unit(cross(p1 - p0, p2 - p0));
    const double reach = options_.max_surface_distance;
    const int here = options_.subdomain_at(centroid);
    return here == hi ? options_.subdomain_at(centroid + reach * normal) == lo
                      : here == lo && options_.subdomain_at(centroid - reach * normal) == hi;
  }

  // The 2-3 flip: the face opposite corner f of t and the tet u across it become three tets around
  // the edge joining their far corners.
  Change plan_face_flip(int t, int f) const {
    const auto& q = tets_[static_cast<std::size_t>(t)];
    const int a = q[static_cast<std::size_t>(f)];
    const int p = q[static_cast<std::size_t>(kFace[f][0])], r1 = q[static_cast<std::size_t>(kFace[f][1])],
              r2 = q[static_cast<std::size_t>(kFace[f][2])];
    int u = -1;
    for (const int x : vertex_tets_[static_cast<std::size_t>(p)]) {
      const auto& w = tets_[static_cast<std::size_t>(x)];
      if (x != t && has(w, r1) && has(w, r2)) {
        u = x;
        break;
      }
    }
    if (u < 0 || subdomain_[static_cast<std::size_t>(u)] != subdomain_[static_cast<std::size_t>(t)]) return {};
    int b = -1;
    for (const int v : tets_[static_cast<std::size_t>(u)])
      if (v != p && v != r1 && v != r2) b = v;
    Change c;
    c.removed = {t, u};
    c.old_min = std::min(quality_[static_cast<std::size_t>(t)], quality_[static_cast<std::size_t>(u)]);
    // (p, r1, r2) turns counter-clockwise seen from b: (p, r1, a, b) and its turns are positive.
    c.added = {{p, r1, a, b}, {r1, r2, a, b}, {r2, p, a, b}};
    c.added_subdomain.assign(3, subdomain_[static_cast<std::size_t>(t)]);
    c.new_min = kInfinity;
    for (const auto& n : c.added) c.new_min = std::min(c.new_min, quality(n));
    return c;
  }

  void apply(const Change& c) {
    const std::uint32_t now = ++clock_;
    for (const int t : c.removed)
      for (const int v : tets_[static_cast<std::size_t>(t)]) star_changed_at_[static_cast<std::size_t>(v)] = now;
    for (const auto& n : c.added)
      for (const int v : n) star_changed_at_[static_cast<std::size_t>(v)] = now;
    for (const int t : c.removed) {
      alive_[static_cast<std::size_t>(t)] = 0;
      for (const int v : tets_[static_cast<std::size_t>(t)]) {
        auto& list = vertex_tets_[static_cast<std::size_t>(v)];
        list.erase(std::find(list.begin(), list.end(), t));
      }
    }
    for (std::size_t k = 0; k < c.added.size(); ++k) {
      const auto& n = c.added[k];
      const int t = static_cast<int>(tets_.size());
      tets_.push_back(n);
      subdomain_.push_back(c.added_subdomain[k]);
      alive_.push_back(1);
      quality_.push_back(quality(n));
      for (const int v : n) vertex_tets_[static_cast<std::size_t>(v)].push_back(t);
    }
    for (const int f : c.removed_faces) remove_face(f);
    for (const auto& tri : c.added_faces) add_face(tri, c.added_face_sides[0], c.added_face_sides[1]);
    for (const auto& [f, beyond] : c.exposed_faces) {
      std::array<int, 3> tri = faces_[static_cast<std::size_t>(f)];
      // Faces leave the larger of their two subdomains; now `beyond` and the outside.
      if (face_sides_[static_cast<std::size_t>(f)][0] != beyond) std::swap(tri[1], tri[2]);
      remove_face(f);
      add_face(tri, beyond, 0);
    }
    if (!c.added_faces.empty() || !c.exposed_faces.empty())
      for (const int v : c.touched)
        if (kind_[static_cast<std::size_t>(v)] != Kind::fixed) reclassify(v);
  }

  // --- vertex insertion ---

  // Where all four corners are held (on patches or where patches meet), a new vertex inside the
  // subdomain may still lift t: in the middle of one of its interior edges, or of its face towards
  // a neighbour of the same subdomain, then smoothed. Kept only if the tets around it then have a
  // larger smallest angle than those they replace, otherwise undone.
  bool insert_vertex(int t, SliverRemovalStats& stats) {
    const std::array<int, 4> q = tets_[static_cast<std::size_t>(t)];
    const int s = subdomain_[static_cast<std::size_t>(t)];
    auto same_subdomain = [&](const std::vector<int>& tets) {
      return std::all_of(tets.begin(), tets.end(), [&](int u) { return subdomain_[static_cast<std::size_t>(u)] == s; });
    };
    for (const auto& e : kEdge) {
      const int a = q[static_cast<std::size_t>(e[0])], b = q[static_cast<std::size_t>(e[1])];
      bool on_patch = false;  // an edge of a boundary or interface triangle
      for (const int f : vertex_faces_[static_cast<std::size_t>(a)])
        on_patch = on_patch || has3(faces_[static_cast<std::size_t>(f)], b);
      if (on_patch) continue;
      std::vector<int> around;
      for (const int u : vertex_tets_[static_cast<std::size_t>(a)])
        if (has(tets_[static_cast<std::size_t>(u)], b)) around.push_back(u);
      if (same_subdomain(around) && try_insertion(0.5 * (point(a) + point(b)), around, {a, b}, s)) {
        ++stats.vertex_insertions;
        return true;
      }
    }
    for (int f = 0; f < 4; ++f) {
      const int p0 = q[static_cast<std::size_t>(kFace[f][0])], p1 = q[static_cast<std::size_t>(kFace[f][1])],
                p2 = q[static_cast<std::size_t>(kFace[f][2])];
      std::vector<int> around{t};
      for (const int u : vertex_tets_[static_cast<std::size_t>(p0)])
        if (u != t && has(tets_[static_cast<std::size_t>(u)], p1) && has(tets_[static_cast<std::size_t>(u)], p2))
          around.push_back(u);
      if (around.size() == 2 && same_subdomain(around) &&
          try_insertion((1.0 / 3) * (point(p0) + point(p1) + point(p2)), around, {p0, p1, p2}, s)) {
        ++stats.vertex_insertions;
        return true;
      }
    }
    return false;
  }

  static bool has3(const std::array<int, 3>& t, int v) { return t[0] == v || t[1] == v || t[2] == v; }

  // A new vertex at `position` on the simplex spanned by `replaced`, which every tet of `around`
  // contains: each of those tets gives way to its copies with one of `replaced` swapped for the new
  // vertex (orientation kept: the vertex lies on the simplex). Then smoothing.
  bool try_insertion(const Vec3& position, const std::vector<int>& around, const std::vector<int>& replaced, int s) {
    double old_min = kInfinity;
    for (const int u : around) old_min = std::min(old_min, quality_[static_cast<std::size_t>(u)]);
    const int m = static_cast<int>(points_.size());
    points_.push_back(position);
    vertex_tets_.emplace_back();
    kind_.push_back(Kind::free);
    patch_.push_back({-1, -1});
    vertex_faces_.emplace_back();
    facet_floor_.push_back(0);
    moved_at_.push_back(0);
    star_changed_at_.push_back(0);
    settled_at_.push_back(0);
    if (!origin_.empty()) origin_.push_back(position);
    Change c;
    c.removed = around;
    for (const int u : around)
      for (const int w : replaced) {
        std::array<int, 4> part = tets_[static_cast<std::size_t>(u)];
        std::replace(part.begin(), part.end(), w, m);
        c.added.push_back(part);
        c.added_subdomain.push_back(s);
      }
    const std::size_t first_new = tets_.size();
    apply(c);
    SliverRemovalStats scratch;
    smooth_vertex(m, scratch);
    double new_min = kInfinity;
    for (const int u : vertex_tets_[static_cast<std::size_t>(m)])
      new_min = std::min(new_min, quality_[static_cast<std::size_t>(u)]);
    if (new_min > old_min + kMinGain) return true;
    // Undone: the new tets and the vertex were the last ones added.
    for (std::size_t n = first_new; n < tets_.size(); ++n)
      for (const int v : tets_[n]) {
        auto& list = vertex_tets_[static_cast<std::size_t>(v)];
        list.erase(std::find(list.begin(), list.end(), static_cast<int>(n)));
      }
    tets_.resize(first_new);
    subdomain_.resize(first_new);
    alive_.resize(first_new);
    quality_.resize(first_new);
    for (const int u : around) {
      alive_[static_cast<std::size_t>(u)] = 1;
      for (const int v : tets_[static_cast<std::size_t>(u)]) vertex_tets_[static_cast<std::size_t>(v)].push_back(u);
    }
    points_.pop_back();
    vertex_tets_.pop_back();
    kind_.pop_back();
    patch_.pop_back();
    vertex_faces_.pop_back();
    facet_floor_.pop_back();
    moved_at_.pop_back();
    star_changed_at_.pop_back();
    settled_at_.pop_back();
    if (!origin_.empty()) origin_.pop_back();
    return false;
  }

  // --- shape smoothing (every vertex, for the mean quality) ---

  // Moves v as smooth_shapes says; writes only v's position and its tets' qualities and radius
  // ratios, and reads only its neighbours' positions, so vertices that share no tet may move at the
  // same time. `shapes` is scratch space.
  bool move_to_shape(std::size_t v, std::vector<tet_shape::Shape>& shapes) {
    const Kind kind = kind_[v];
    const auto& star = vertex_tets_[v];
    if (kind == Kind::fixed || star.empty()) return false;
    const int vi = static_cast<int>(v);
    const Vec3 x = points_[v];
    Vec3 sum;
    double weight = 0, old_alpha = 0, old_min = kInfinity;
    for (const int t : star) {
      const auto& q = tets_[static_cast<std::size_t>(t)];
      const double w = volume(q);
      Vec3 centre;
      if (!(w > 0) || !circumcentre(q, centre)) {
        weight = 0;
        break;
      }
      sum = sum + w * centre;
      weight += w;
      old_alpha += shape_alpha_[static_cast<std::size_t>(t)];
      old_min = std::min(old_min, quality_[static_cast<std::size_t>(t)]);
    }
    if (!(weight > 0)) return false;
    // The optimal Delaunay position first, then the centroid of the neighbours (Laplacian).
    Vec3 centroid;
    std::size_t neighbours = 0;
    for (const int t : star)
      for (const int w : tets_[static_cast<std::size_t>(t)])
        if (w != vi) centroid = centroid + point(w), ++neighbours;
    centroid = (1 / static_cast<double>(neighbours)) * centroid;
    const Vec3 odt = (1 / weight) * sum;
    const double floor = std::min(old_min, options_.target);
    const tet_shape::CosineFloor below(floor, range_sum_);
    // A sliding vertex moves in the patch's tangent plane at x, then back onto the patch.
    Vec3 normal;
    double reach = kInfinity;
    if (kind == Kind::sliding) {
      normal = vertex_normal(vi, x);
      for (const int t : star)
        for (const int w : tets_[static_cast<std::size_t>(t)])
          if (w != vi) reach = std::min(reach, norm(point(w) - x));
    }
    for (const auto& [goal, step] : {std::pair<Vec3, double>{odt, 1.0}, {odt, 0.5}, {centroid, 1.0}, {centroid, 0.5}}) {
      Vec3 y = x + step * (goal - x);
      if (kind == Kind::sliding) {
        y = y - dot(y - x, normal) * normal;
        if (!project(vi, y, normal, 0.5 * reach, y)) continue;
      }
      // Every tet at least at the floor, then a better mean radius ratio, then the surface's own
      // conditions (cosines first: an arc cosine per tet only for the move taken).
      bool is_refused = false;
      double new_alpha = 0;
      shapes.clear();
      for (const int t : star) {
        const auto& q = tets_[static_cast<std::size_t>(t)];
        Vec3 p[4];
        for (std::size_t i = 0; i < 4; ++i) p[i] = q[i] == vi ? y : point(q[i]);
        shapes.push_back(tet_shape::shape(p[0], p[1], p[2], p[3]));
        if (below.is_below(shapes.back())) {
          is_refused = true;
          break;
        }
        new_alpha += shapes.back().radius_ratio;
      }
      if (is_refused || !(new_alpha > old_alpha + 1e-9 * static_cast<double>(star.size()))) continue;
      if (kind == Kind::sliding && !is_surface_move_allowed(vi, y)) continue;
      points_[v] = y;
      // The values just computed at y are those of the tets now: no second computation.
      for (std::size_t k = 0; k < star.size(); ++k) {
        quality_[static_cast<std::size_t>(star[k])] =
            quality_of_cosines(shapes[k].largest_cosine, shapes[k].smallest_cosine);
        shape_alpha_[static_cast<std::size_t>(star[k])] = shapes[k].radius_ratio;
      }
      return true;
    }
    return false;
  }

  // Whether v's last evaluation by move_to_shape found no move and nothing it depends on has changed
  // since (its tets, their corners' positions): it would find none again.
  bool is_settled(std::size_t v) const {
    const std::uint32_t at = settled_at_[v];
    if (at == 0 || star_changed_at_[v] >= at) return false;
    for (const int t : vertex_tets_[v])
      for (const int w : tets_[static_cast<std::size_t>(t)])
        if (moved_at_[static_cast<std::size_t>(w)] >= at) return false;
    return true;
  }

  // Vertices that may move, in classes of which no two share a tet (greedy colouring in index
  // order): the vertices of one class move independently, in parallel, and the result is the same
  // for any thread count.
  std::vector<std::vector<int>> independent_classes() const {
    std::vector<int> colour(points_.size(), -1);
    std::vector<std::vector<int>> classes;
    std::vector<int> taken;  // colours of v's neighbours
    for (std::size_t v = 0; v < points_.size(); ++v) {
      if (kind_[v] == Kind::fixed || vertex_tets_[v].empty()) continue;
      taken.clear();
      for (const int t : vertex_tets_[v])
        for (const int w : tets_[static_cast<std::size_t>(t)])
          if (colour[static_cast<std::size_t>(w)] >= 0) taken.push_back(colour[static_cast<std::size_t>(w)]);
      std::sort(taken.begin(), taken.end());
      int c = 0;
      for (const int u : taken)
        if (u == c)
          ++c;
        else if (u > c)
          break;
      colour[v] = c;
      if (static_cast<std::size_t>(c) == classes.size()) classes.emplace_back();
      classes[static_cast<std::size_t>(c)].push_back(static_cast<int>(v));
    }
    return classes;
  }

  // One pass over the vertices that may move, class by class (independent_classes): each goes to
  // its optimal Delaunay position (the volume-weighted mean of its tets' circumcentres, Chen and
  // Holst's ODT smoothing; along the patch for a sliding vertex), or halfway there, if that raises
  // its tets' mean radius ratio and keeps their smallest quality at least min(before, target).
  // Returns the moves.
  std::size_t smooth_shapes(SliverRemovalStats& stats) {
    std::size_t moves = 0;
    is_shaping_ = true;
    // Each tet's radius ratio, kept up to date by the moves: a tet is in four stars.
    shape_alpha_.assign(tets_.size(), 0);
    parallel_for(tets_.size(), options_.threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t t = begin; t < end; ++t)
        if (alive_[t]) shape_alpha_[t] = radius_ratio(tets_[t]);
    });
    const auto classes = independent_classes();
    for (const std::vector<int>& members : classes) {
      std::vector<std::uint8_t> moved(members.size(), 0);
      const std::uint32_t now = ++clock_;
      // A vertex costs microseconds (its star's tets at up to four positions): chunks of 64 let the
      // threads share a small tissue's classes of a few hundred vertices.
      parallel_for(members.size(), options_.threads, 64, [&](std::size_t begin, std::size_t end) {
        std::vector<tet_shape::Shape> shapes;
        for (std::size_t k = begin; k < end; ++k) {
          const std::size_t v = static_cast<std::size_t>(members[k]);
          if (is_settled(v)) {
            moved[k] = 2;
            continue;
          }
          moved[k] = move_to_shape(v, shapes) ? 1 : 0;
          if (moved[k])
            moved_at_[v] = now;
          else
            settled_at_[v] = now;
        }
      });
      for (const std::uint8_t m : moved) moves += m == 1;
    }
    // Then the interior flips (edge removals, 2-3 flips) of the tets still below kShapeFlipBelow,
    // worst first: smoothing alone cannot leave the connectivity CGAL made. After the first pass
    // only the tets below the target: of those above it, under 2% flip in a later pass (the frog's
    // blood: 12,656 of 61,609 in the first, 2,292 of 46,097 in the second, fewer after), and
    // trying them all again took two thirds of the shape smoothing's time, for 0.001 of mean alpha.
    const double flip_below = stats.shape_passes <= 1 ? kShapeFlipBelow : std::min(kShapeFlipBelow, options_.target);
    std::vector<int> poor;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t] && quality_[t] < flip_below) poor.push_back(static_cast<int>(t));
    std::sort(poor.begin(), poor.end(), [this](int a, int b) {
      return quality_[static_cast<std::size_t>(a)] != quality_[static_cast<std::size_t>(b)]
                 ? quality_[static_cast<std::size_t>(a)] < quality_[static_cast<std::size_t>(b)]
                 : a < b;
    });
    moves += flip_poor_tets(poor, flip_below, stats);
    is_shaping_ = false;
    stats.shape_moves += moves;
    return moves;
  }

  // 3 r_in / R of tet q (1 for a regular tet); 0 when not positive.
  double radius_ratio(const std::array<int, 4>& q) const {
    return tet_shape::shape(point(q[0]), point(q[1]), point(q[2]), point(q[3])).radius_ratio;
  }

  bool circumcentre(const std::array<int, 4>& q, Vec3& out) const {
    const Vec3 p0 = point(q[0]);
    const Vec3 u = point(q[1]) - p0, w = point(q[2]) - p0, z = point(q[3]) - p0;
    const double six_volume = dot(cross(u, w), z);
    if (!(six_volume > 0)) return false;
    out = p0 + (1 / (2 * six_volume)) *
                   (squared_norm(u) * cross(w, z) + squared_norm(w) * cross(z, u) + squared_norm(z) * cross(u, w));
    return true;
  }

  // --- vertex smoothing ---

  // The smallest quality around v with v at x; kRefused when a tet would invert, or when a sliding
  // vertex's triangles would get too thin or turn.
  // Stops early, with a value at most `bound`, once a tet is at most `bound`: the callers only want
  // to know whether a position beats it (most trial positions fail at the first tets).
  // When `values` is given and the result is above `bound`, it receives each tet's quality.
  double star_quality(int v, const Vec3& x, double bound = -kInfinity, std::vector<double>* values = nullptr) const {
    double smallest = kInfinity;
    if (values != nullptr) values->clear();
    for (const int t : vertex_tets_[static_cast<std::size_t>(v)]) {
      const double q = quality(tets_[static_cast<std::size_t>(t)], v, x);
      if (values != nullptr) values->push_back(q);
      smallest = std::min(smallest, q);
      if (smallest <= bound) return smallest;
    }
    if (smallest <= kRefused || kind_[static_cast<std::size_t>(v)] != Kind::sliding) return smallest;
    return is_surface_move_allowed(v, x) ? smallest : kRefused;
  }

  // Whether sliding vertex v may go to x as far as its boundary triangles are concerned: none gets
  // too thin or turns far, and (max_vertex_drift) they still pass near v's old place.
  bool is_surface_move_allowed(int v, const Vec3& x) const {
    for (const int f : vertex_faces_[static_cast<std::size_t>(v)]) {
      const std::array<Vec3, 3> p = face_corners(f, v, x);
      if (smallest_triangle_angle(p[0], p[1], p[2]) < facet_floor_[static_cast<std::size_t>(v)]) return false;
      // Far turns of the surface would show in the boundary's normals: 45 degrees at most.
      if (dot(unit(cross(p[1] - p[0], p[2] - p[0])), face_normal_[static_cast<std::size_t>(f)]) < std::sqrt(0.5))
        return false;
    }
    if (!(options_.max_vertex_drift > 0)) return true;
    return is_shaping_ ? keeps_samples_covered(v, x) : stays_near_its_place(v, x);
  }

  // The sliver removal's moves, few and each for a tet below the target: the vertex's new triangles
  // pass within max_vertex_drift of where it is.
  bool stays_near_its_place(int v, const Vec3& x) const {
    const Vec3 old = point(v);
    double nearest = kInfinity;
    for (const int f : vertex_faces_[static_cast<std::size_t>(v)]) {
      const std::array<Vec3, 3> p = face_corners(f, v, x);
      nearest = std::min(nearest, squared_norm(closest_point_on_triangle(old, p[0], p[1], p[2]) - old));
    }
    return nearest <= options_.max_vertex_drift * options_.max_vertex_drift;
  }

  // Every surface vertex is a sample of the surface where the mesher put it (origin_): the mesh's
  // surface must keep passing within max_vertex_drift of it, or a vertex sliding off the tip of a
  // thin part or the rim of a crevice takes the part with it. Bounded from where each vertex was at
  // the start, not where it is (moves within a bound of the current place add up: the duodenum's
  // crevice tip closed so, 0.83 -> 1.11 mm from its labels). A move of v changes the triangles at
  // v: v's own sample must stay covered by them (or, if a boundary flip already left it farther,
  // get no farther); a neighbour w's sample that these triangles covered must stay covered by them
  // (w's other triangles keep covering what they covered: they do not hold v). Reads only v's
  // triangles' corners, none of which moves while v does, so the shape smoothing's threads agree.
  bool keeps_samples_covered(int v, const Vec3& x) const {
    const double limit = options_.max_vertex_drift * options_.max_vertex_drift;
    const auto& fan = vertex_faces_[static_cast<std::size_t>(v)];
    // The squared distances of sample s to v's triangles that hold w, before and after the move.
    auto distances = [&](int w, const Vec3& s) {
      double before = kInfinity, after = kInfinity;
      for (const int f : fan) {
        if (!has3(faces_[static_cast<std::size_t>(f)], w)) continue;
        const std::array<Vec3, 3> now = face_corners(f, -1, {}), moved = face_corners(f, v, x);
        before = std::min(before, squared_norm(closest_point_on_triangle(s, now[0], now[1], now[2]) - s));
        after = std::min(after, squared_norm(closest_point_on_triangle(s, moved[0], moved[1], moved[2]) - s));
      }
      return std::pair<double, double>{before, after};
    };
    const auto [own_before, own_after] = distances(v, origin_[static_cast<std::size_t>(v)]);
    if (own_after > limit && own_after > own_before) return false;
    std::array<int, 16> seen{};
    std::size_t n_seen = 0;
    for (const int f : fan)
      for (const int w : faces_[static_cast<std::size_t>(f)]) {
        const Vec3& sample = origin_[static_cast<std::size_t>(w)];
        // A vertex where it started is a corner of its triangles: its sample stays covered.
        if (w == v || sample == point(w)) continue;
        if (std::find(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(n_seen), w) !=
            seen.begin() + static_cast<std::ptrdiff_t>(n_seen))
          continue;
        if (n_seen < seen.size()) seen[n_seen++] = w;
        const auto [before, after] = distances(w, sample);
        if (before <= limit && after > limit) return false;
      }
    return true;
  }

  Vec3 vertex_normal(int v, const Vec3& x) const {
    Vec3 sum;
    for (const int f : vertex_faces_[static_cast<std::size_t>(v)]) {
      const std::array<Vec3, 3> p = face_corners(f, v, x);
      sum = sum + cross(p[1] - p[0], p[2] - p[0]);
    }
    return unit(sum);
  }

  // The corners of boundary triangle f with vertex v at x.
  std::array<Vec3, 3> face_corners(int f, int v, const Vec3& x) const {
    std::array<Vec3, 3> p;
    for (std::size_t i = 0; i < 3; ++i) {
      const int w = faces_[static_cast<std::size_t>(f)][i];
      p[i] = w == v ? x : point(w);
    }
    return p;
  }

  // Back onto the patch: bisection along the normal between the two subdomains it separates.
  bool project(int v, const Vec3& x, const Vec3& normal, double reach, Vec3& out) const {
    const auto [hi, lo] = patch_[static_cast<std::size_t>(v)];
    Vec3 inside = x - reach * normal, outside = x + reach * normal;
    if (options_.subdomain_at(inside) != hi || options_.subdomain_at(outside) != lo) return false;
    while (norm(outside - inside) > options_.projection_tolerance) {
      const Vec3 middle = 0.5 * (inside + outside);
      const int s = options_.subdomain_at(middle);
      if (s == hi)
        inside = middle;
      else if (s == lo)
        outside = middle;
      else
        return false;  // a third subdomain in between
    }
    out = 0.5 * (inside + outside);
    return true;
  }

  // Hill climbing on the worst tet around v: along the gradient of its angle (then of all tets
  // within a degree of it, then the axes), the longest step of a halving series that raises the
  // smallest angle around v.
  bool smooth_vertex(int v, SliverRemovalStats& stats) {
    const Kind kind = kind_[static_cast<std::size_t>(v)];
    if (kind == Kind::fixed) return false;
    const auto& star = vertex_tets_[static_cast<std::size_t>(v)];
    Vec3 x = points_[static_cast<std::size_t>(v)];
    double shortest = kInfinity;
    for (const int t : star)
      for (const int w : tets_[static_cast<std::size_t>(t)])
        if (w != v) shortest = std::min(shortest, norm(points_[static_cast<std::size_t>(w)] - x));
    if (!(shortest > 0) || shortest == kInfinity) return false;
    double current = star_quality(v, x);
    if (current <= kRefused) return false;
    const double h = 1e-5 * shortest;
    bool is_moved = false;
    for (int iteration = 0; iteration < 30; ++iteration) {
      std::vector<double> values;
      values.reserve(star.size());
      for (const int t : star) values.push_back(quality(tets_[static_cast<std::size_t>(t)], v, x));
      const double worst = *std::min_element(values.begin(), values.end());
      auto gradient = [&](std::size_t k) {
        const auto& q = tets_[static_cast<std::size_t>(star[k])];
        Vec3 g;
        for (int axis = 0; axis < 3; ++axis) {
          Vec3 e;
          (axis == 0 ? e.x : axis == 1 ? e.y : e.z) = h;
          const double d = (quality(q, v, x + e) - quality(q, v, x - e)) / (2 * h);
          (axis == 0 ? g.x : axis == 1 ? g.y : g.z) = d;
        }
        return g;
      };
      std::vector<Vec3> directions;
      Vec3 active_sum;
      for (std::size_t k = 0; k < star.size(); ++k) {
        if (values[k] > worst + 1) continue;
        const Vec3 g = unit(gradient(k));
        if (values[k] == worst && directions.empty()) directions.push_back(g);
        active_sum = active_sum + g;
      }
      directions.push_back(unit(active_sum));
      for (int axis = 0; axis < 3; ++axis)
        for (const double sign : {1.0, -1.0}) {
          Vec3 e;
          (axis == 0 ? e.x : axis == 1 ? e.y : e.z) = sign;
          directions.push_back(e);
        }
      const Vec3 normal = kind == Kind::sliding ? vertex_normal(v, x) : Vec3{};
      bool is_better = false;
      for (Vec3 d : directions) {
        if (kind == Kind::sliding) d = unit(d - dot(d, normal) * normal);
        if (squared_norm(d) == 0) continue;
        for (double step = 0.2 * shortest; step > 1e-4 * shortest; step *= 0.5) {
          Vec3 y = x + step * d;
          if (kind == Kind::sliding && !project(v, y, normal, 0.5 * shortest, y)) continue;
          const double value = star_quality(v, y, current + kMinGain);
          if (value > current + kMinGain) {
            x = y;
            current = value;
            is_better = true;
            break;
          }
        }
        if (is_better) break;
      }
      if (!is_better) break;
      is_moved = true;
    }
    if (!is_moved) return false;
    points_[static_cast<std::size_t>(v)] = x;
    moved_at_[static_cast<std::size_t>(v)] = ++clock_;
    for (const int t : star) quality_[static_cast<std::size_t>(t)] = quality(tets_[static_cast<std::size_t>(t)]);
    ++(kind == Kind::sliding ? stats.surface_vertex_moves : stats.vertex_moves);
    return true;
  }

  void compact() {
    std::size_t n = 0;
    for (std::size_t t = 0; t < tets_.size(); ++t) {
      if (!alive_[t]) continue;
      tets_[n] = tets_[t];
      subdomain_[n] = subdomain_[t];
      quality_[n] = quality_[t];
      alive_[n] = 1;
      ++n;
    }
    tets_.resize(n);
    subdomain_.resize(n);
    quality_.resize(n);
    alive_.resize(n);
  }

  std::vector<Vec3>& points_;
  std::vector<std::array<int, 4>>& tets_;
  std::vector<int>& subdomain_;
  const SliverRemovalOptions& options_;
  const bool has_max_target_;
  const bool is_symmetric_;  // max_target = 180 - target
  const double range_sum_;   // target + max_target, infinite without a max_target (tet_shape::CosineFloor)
  std::vector<std::uint8_t> alive_;
  std::vector<double> quality_;
  std::vector<std::vector<int>> vertex_tets_;
  std::vector<Kind> kind_;
  std::vector<std::array<int, 2>> patch_;       // sliding vertices: (larger, smaller) subdomain of their patch
  std::vector<std::array<int, 3>> faces_;       // boundary and interface triangles, out of the larger subdomain
  std::vector<std::array<int, 2>> face_sides_;  // (larger, smaller) subdomain
  std::vector<std::uint8_t> face_alive_;
  std::vector<Vec3> face_normal_;  // their unit normals before any move
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<double> facet_floor_;  // smallest angle a vertex's triangles may get, degrees
  std::vector<Vec3> origin_;         // where each vertex was at the start (max_vertex_drift); not new ones
  bool is_shaping_ = false;          // in the shape smoothing: drift bounded from origin_
  std::vector<double> shape_alpha_;  // radius ratio of each tet during a pass of the shape smoothing
  // What the shape smoothing needs to skip a vertex that found no move and whose surroundings are
  // as they were (is_settled): a clock that ticks per class and per change of the tets, and per
  // vertex when it last moved, when its tets last changed, and when it last found no move (0 = never).
  std::uint32_t clock_ = 0;
  std::vector<std::uint32_t> moved_at_, star_changed_at_, settled_at_;
};

}  // namespace

double min_dihedral_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  double largest = 0, smallest = 0;
  if (!dihedral_cosines(a, b, c, d, largest, smallest)) return -1;
  return std::acos(std::min(largest, 1.0)) * kDegrees;
}

DihedralRange dihedral_range(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  double largest = 0, smallest = 0;
  if (!dihedral_cosines(a, b, c, d, largest, smallest)) return {-1, -1};
  return {std::acos(std::min(largest, 1.0)) * kDegrees, std::acos(std::max(smallest, -1.0)) * kDegrees};
}

SliverRemovalStats remove_slivers(std::vector<Vec3>& points, std::vector<std::array<int, 4>>& tets,
                                  std::vector<int>& subdomain, const SliverRemovalOptions& options,
                                  std::vector<BoundaryTriangle>* boundary) {
  Improver improver(points, tets, subdomain, options);
  const SliverRemovalStats stats = improver.run();
  if (boundary != nullptr) *boundary = improver.boundary();
  return stats;
}

}  // namespace core
