// Garland-Heckbert edge collapse (decimate.h, method `quadric`) on decimation::Mesh.
//
// Written here rather than through OpenMesh's Decimater or CGAL's edge_collapse: on the 1M-triangle
// geodesic sphere to 10% (one core, busy machine) CGAL 5.5's edge_collapse with
// GarlandHeckbert_plane_policies took 13.7 s of CPU and OpenMesh 9's DecimaterT (ModQuadric +
// ModNormalFlipping) 18.9 s, against 7.2 s for vtkQuadricDecimation and about 4 s for this file
// (bench/decimate). And the max_error bound must run when an edge is about to collapse, not each
// time a cost is refreshed (OpenMesh's modules only see the latter).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "libcore/surface/decimation_heap.h"
#include "libcore/surface/decimation_methods.h"
#include "libcore/surface/triangle_geometry.h"

namespace core::decimation {
namespace {

constexpr double pi = 3.14159265358979323846;
// Weight of the plane that holds a boundary edge in place, relative to the area weight of faces.
constexpr double boundary_weight = 1000.0;

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

//! Sum of weighted squared distances to planes: p^T A p + 2 b.p + c, A symmetric.
struct Quadric {
  double a2 = 0, ab = 0, ac = 0, b2 = 0, bc = 0, c2 = 0;  // A
  double ad = 0, bd = 0, cd = 0;                          // b
  double d2 = 0;                                          // c

  static Quadric plane(Vec3 n, double d, double w) {
    Quadric q;
    q.a2 = w * n.x * n.x, q.ab = w * n.x * n.y, q.ac = w * n.x * n.z;
    q.b2 = w * n.y * n.y, q.bc = w * n.y * n.z, q.c2 = w * n.z * n.z;
    q.ad = w * n.x * d, q.bd = w * n.y * d, q.cd = w * n.z * d;
    q.d2 = w * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a2 += o.a2, ab += o.ab, ac += o.ac, b2 += o.b2, bc += o.bc, c2 += o.c2;
    ad += o.ad, bd += o.bd, cd += o.cd, d2 += o.d2;
    return *this;
  }
  friend Quadric operator+(Quadric a, const Quadric& b) { return a += b; }

  double error(Vec3 p) const {
    const double e = p.x * (a2 * p.x + 2 * (ab * p.y + ac * p.z + ad)) + p.y * (b2 * p.y + 2 * (bc * p.z + bd)) +
                     p.z * (c2 * p.z + 2 * cd) + d2;
    return std::max(e, 0.0);
  }
  //! The point of least error, when A is well conditioned.
  bool minimum(Vec3* p) const {
    // Cofactors of the symmetric A.
    const double c00 = b2 * c2 - bc * bc, c01 = ac * bc - ab * c2, c02 = ab * bc - ac * b2;
    const double det = a2 * c00 + ab * c01 + ac * c02;
    const double scale = a2 + b2 + c2;
    // A flat or creased neighbourhood has a rank-deficient A: no unique optimum.
    if (!(std::abs(det) > 1e-9 * scale * scale * scale)) return false;
    const double c11 = a2 * c2 - ac * ac, c12 = ab * ac - a2 * bc, c22 = a2 * b2 - ab * ab;
    const double inv = -1.0 / det;
    *p = {inv * (c00 * ad + c01 * bd + c02 * cd), inv * (c01 * ad + c11 * bd + c12 * cd),
          inv * (c02 * ad + c12 * bd + c22 * cd)};
    return is_finite(*p);
  }
};

// 16 bytes, so that the four children of a heap node share a cache line or two. Versions only
// grow, so their sum is unchanged exactly when neither vertex changed. The cost is rounded to float:
// the order changes only among edges whose costs agree to 7 digits.
struct Entry {
  float cost;
  int a, b;
  std::uint32_t versions;
};
// (cost, a, b) is a total order, so the collapse order and the result are deterministic.
struct IsBefore {
  bool operator()(const Entry& x, const Entry& y) const {
    if (x.cost != y.cost) return x.cost < y.cost;
    if (x.a != y.a) return x.a < y.a;
    return x.b < y.b;
  }
};

class QuadricDecimator {
 public:
  QuadricDecimator(Mesh& mesh, const DecimateParams& params, ErrorBound* bound)
      : mesh_(mesh),
        bound_(bound),
        cos_max_normal_change_(std::cos(params.max_normal_change * pi / 180.0)),
        min_quality_(params.min_face_quality),
        quadrics_(mesh.n_vertices()),
        version_(mesh.n_vertices(), 0),
        is_blocked_(mesh.n_vertices(), 0) {}

  MethodStats run(std::size_t target_faces, const Progress& progress) {
    init_quadrics();
    std::vector<Entry> entries;
    for (int a = 0; a < static_cast<int>(mesh_.n_vertices()); ++a) {
      mesh_.neighbours(a, neighbours_);
      for (int b : neighbours_) {
        Entry e;
        if (a < b && make_entry(a, b, &e)) entries.push_back(e);
      }
    }
    heap_.assign(std::move(entries));

    const std::size_t faces_in = mesh_.n_alive_faces();
    const std::size_t to_remove = faces_in > target_faces ? faces_in - target_faces : 0;
    while (mesh_.n_alive_faces() > target_faces && !heap_.empty()) {
      const Entry e = heap_.top();
      heap_.pop();
      if (!is_live(e)) continue;
      if (!try_collapse(e.a, e.b)) {
        is_blocked_[idx(e.a)] = is_blocked_[idx(e.b)] = 1;
        continue;
      }
      ++stats_.operations;
      if (stats_.operations % 8192 == 0) {
        progress.update(faces_in - mesh_.n_alive_faces(), to_remove);
        // About 1.5 edges per face are live; drop the stale entries once they are the majority.
        if (heap_.size() > 3 * mesh_.n_alive_faces()) heap_.filter([this](const Entry& x) { return is_live(x); });
      }
    }
    progress(1.0);
    return stats_;
  }

 private:
  void init_quadrics() {
    for (std::size_t f = 0; f < mesh_.n_face_slots(); ++f) {
      const auto& t = mesh_.face(static_cast<int>(f));
      const Vec3 n2 = area_normal(mesh_.point(t[0]), mesh_.point(t[1]), mesh_.point(t[2]));
      const double length = norm(n2);
      if (!(length > 0)) continue;
      const Vec3 n = (1.0 / length) * n2;
      const Quadric q = Quadric::plane(n, -dot(n, mesh_.point(t[0])), 0.5 * length);
      for (int v : t) quadrics_[idx(v)] += q;
      // A boundary edge (one face) also gets the plane through it perpendicular to its face.
      for (int i = 0; i < 3; ++i) {
        const int a = t[static_cast<std::size_t>(i)], b = t[static_cast<std::size_t>((i + 1) % 3)];
        if (mesh_.edge_valence(a, b) != 1) continue;
        const Vec3 edge = mesh_.point(b) - mesh_.point(a);
        const Vec3 m2 = cross(edge, n);
        const double m_length = norm(m2);
        if (!(m_length > 0)) continue;
        const Vec3 m = (1.0 / m_length) * m2;
        const Quadric side = Quadric::plane(m, -dot(m, mesh_.point(a)), boundary_weight * squared_norm(edge));
        quadrics_[idx(a)] += side;
        quadrics_[idx(b)] += side;
      }
    }
  }

  //! Where the merged vertex of edge (a, b) goes, and which of the two stays.
  Vec3 placement(int a, int b, const Quadric& q, int* keep) const {
    *keep = mesh_.is_locked(b) ? b : a;
    if (mesh_.is_locked(a)) return mesh_.point(a);
    if (mesh_.is_locked(b)) return mesh_.point(b);
    const Vec3 pa = mesh_.point(a), pb = mesh_.point(b);
    const Vec3 mid = 0.5 * (pa + pb);
    Vec3 p;
    // The free optimum, unless it lies far from the edge (a nearly singular system).
    if (q.minimum(&p) && squared_norm(p - mid) <= 4.0 * squared_norm(pb - pa)) return p;
    // Else the best point on the segment: the error is quadratic along it.
    const Vec3 d = pb - pa;
    const double qa = q.error(pa), qb = q.error(pb), qm = q.error(mid);
    // e(t) = qa + t (4 qm - 3 qa - qb) + t^2 (2 qa + 2 qb - 4 qm)
    const double c2 = 2 * qa + 2 * qb - 4 * qm, c1 = 4 * qm - 3 * qa - qb;
    double t = 0.5;
    if (c2 > 0) t = std::clamp(-c1 / (2 * c2), 0.0, 1.0);
    Vec3 best = pa + t * d;
    double best_error = q.error(best);
    for (const Vec3& candidate : {pa, pb, mid}) {
      const double error = q.error(candidate);
      if (error < best_error) best = candidate, best_error = error;
    }
    return best;
  }

  bool is_live(const Entry& e) const {
    return version_[idx(e.a)] + version_[idx(e.b)] == e.versions;
  }

  bool make_entry(int a, int b, Entry* e) const {
    if (mesh_.is_locked(a) && mesh_.is_locked(b)) return false;
    const Quadric q = quadrics_[idx(a)] + quadrics_[idx(b)];
    int keep = a;
    const Vec3 p = placement(a, b, q, &keep);
    const double cost = std::min(q.error(p), static_cast<double>(std::numeric_limits<float>::max()));
    *e = {static_cast<float>(cost), std::min(a, b), std::max(a, b), version_[idx(a)] + version_[idx(b)]};
    return true;
  }

  void push_edges_of(int v, int skip) {
    mesh_.neighbours(v, scratch_);
    for (int w : scratch_) {
      Entry e;
      if (w != skip && make_entry(v, w, &e)) heap_.push(e);
    }
  }

  bool has_face_with(int v, int x, int y) const {
    for (int f : mesh_.faces_of(v)) {
      const auto& t = mesh_.face(f);
      const bool has_x = t[0] == x || t[1] == x || t[2] == x;
      const bool has_y = t[0] == y || t[1] == y || t[2] == y;
      if (has_x && has_y) return true;
    }
    return false;
  }

  bool try_collapse(int a, int b) {
    mesh_.edge_faces(a, b, edge_faces_);
    if (edge_faces_.empty() || edge_faces_.size() > 2) return false;
    const bool is_interior = edge_faces_.size() == 2;
    int opposite[2] = {-1, -1};
    for (std::size_t i = 0; i < edge_faces_.size(); ++i) {
      for (int v : mesh_.face(edge_faces_[i])) {
        if (v != a && v != b) opposite[i] = v;
      }
    }
    // Joining two boundary vertices through the interior pinches the surface.
    if (is_interior && (opposite[0] == opposite[1] || (mesh_.is_boundary_vertex(a) && mesh_.is_boundary_vertex(b)))) {
      return false;
    }
    // An ear whose two other edges are boundary edges would vanish with its shell.
    if (!is_interior && mesh_.edge_valence(a, opposite[0]) == 1 && mesh_.edge_valence(b, opposite[0]) == 1) {
      return false;
    }
    // Link condition: the only common neighbours of a and b are the opposite vertices...
    mesh_.neighbours(a, neighbours_);
    mesh_.neighbours(b, scratch_);
    for (int w : scratch_) {
      if (w == opposite[0] || w == opposite[1] || w == a) continue;
      if (std::find(neighbours_.begin(), neighbours_.end(), w) != neighbours_.end()) return false;
    }
    // ... and the edge between them is not in both links (a tetrahedron would collapse flat).
    if (is_interior && has_face_with(a, opposite[0], opposite[1]) && has_face_with(b, opposite[0], opposite[1])) {
      return false;
    }

    const Quadric q = quadrics_[idx(a)] + quadrics_[idx(b)];
    int keep = a;
    const Vec3 p = placement(a, b, q, &keep);
    const int removed = keep == a ? b : a;

    // The faces that survive, moved: no flip, no degenerate face, no new needle.
    survivors_.clear();
    new_faces_.clear();
    double worst_old_quality = 1.0;
    for (int f : edge_faces_) {
      const auto& t = mesh_.face(f);
      worst_old_quality = std::min(worst_old_quality, triangle_quality(mesh_.point(t[0]), mesh_.point(t[1]), mesh_.point(t[2])));
    }
    for (int v : {a, b}) {
      for (int f : mesh_.faces_of(v)) {
        if (f == edge_faces_[0] || (is_interior && f == edge_faces_[1])) continue;
        const auto& t = mesh_.face(f);
        Triangle before = {mesh_.point(t[0]), mesh_.point(t[1]), mesh_.point(t[2])};
        Triangle after = before;
        for (std::size_t i = 0; i < 3; ++i) {
          if (t[i] == a || t[i] == b) after[i] = p;
        }
        const Vec3 n0 = area_normal(before[0], before[1], before[2]);
        const Vec3 n1 = area_normal(after[0], after[1], after[2]);
        const double l0 = norm(n0), l1 = norm(n1);
        if (!(l1 > 0) || dot(n0, n1) <= cos_max_normal_change_ * l0 * l1) return false;
        const double q_before = triangle_quality(before[0], before[1], before[2]);
        worst_old_quality = std::min(worst_old_quality, q_before);
        survivors_.push_back(f);
        new_faces_.push_back(after);
      }
    }
    for (const Triangle& t : new_faces_) {
      const double quality = triangle_quality(t[0], t[1], t[2]);
      if (quality < min_quality_ && quality < worst_old_quality) return false;
    }
    if (bound_) {
      old_faces_.assign(edge_faces_.begin(), edge_faces_.end());
      old_faces_.insert(old_faces_.end(), survivors_.begin(), survivors_.end());
      if (!bound_->allows(old_faces_, new_faces_)) {
        ++stats_.refused_by_error;
        return false;
      }
    }

    // Collapse: `removed` merges into `keep`, which moves to p.
    for (int f : edge_faces_) mesh_.remove_face(f);
    mesh_.move_faces(removed, keep);
    mesh_.set_point(keep, p);
    quadrics_[idx(keep)] = q;
    ++version_[idx(keep)];
    ++version_[idx(removed)];
    if (bound_) bound_->commit(survivors_);

    push_edges_of(keep, -1);
    // Neighbours whose edges were refused may be collapsible now that their surroundings changed.
    mesh_.neighbours(keep, neighbours_);
    for (int w : neighbours_) {
      if (!is_blocked_[idx(w)]) continue;
      is_blocked_[idx(w)] = 0;
      push_edges_of(w, keep);
    }
    return true;
  }

  Mesh& mesh_;
  ErrorBound* bound_;
  double cos_max_normal_change_;
  double min_quality_;
  std::vector<Quadric> quadrics_;
  std::vector<std::uint32_t> version_;
  std::vector<std::uint8_t> is_blocked_;
  QuaternaryHeap<Entry, IsBefore> heap_;
  MethodStats stats_;
  // Scratch, kept to avoid allocations per collapse.
  std::vector<int> neighbours_, scratch_, edge_faces_, survivors_, old_faces_;
  std::vector<Triangle> new_faces_;
};

}  // namespace

MethodStats decimate_quadric(Mesh& mesh, std::size_t target_faces, const DecimateParams& params, ErrorBound* bound,
                             const Progress& progress) {
  QuadricDecimator decimator(mesh, params, bound);
  return decimator.run(target_faces, progress);
}

}  // namespace core::decimation
