// Vertex removal as vtkDecimatePro and the thesis (section 2.6.2, after Schroeder, Zarge and
// Lorensen 1992) describe it (decimate.h, method `pro`), on decimation::Mesh.
//
// vtkDecimatePro itself only ever collapses the vertex onto one of its neighbours (a fan); the
// recursive split-plane triangulation here can also choose a zig-zag, so a few more vertices can go
// where vtkDecimatePro stalls with PreserveTopology on (on the frog's tissues at 0.9: 0.62-0.69
// reached, 0.2-0.4 % above vtkDecimatePro; most remaining vertices are corners at 15 degrees).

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

std::size_t idx(int i) { return static_cast<std::size_t>(i); }

enum class VertexType { simple, boundary, interior_edge, junction, corner, non_manifold, degenerate, fixed };

//! A vertex's star, ordered: face i is (v, loop[i], loop[i + 1]) (closed: modulo the loop's size).
struct Star {
  VertexType type = VertexType::fixed;
  bool is_closed = true;
  std::vector<int> loop;
  std::vector<int> faces;
  std::vector<Vec3> normals;  // unit normal per face (zero when degenerate)
  std::vector<double> areas;
  Vec3 normal;                // area-weighted average, unit
  Vec3 centre;                // area-weighted face centres
  int feature[2] = {-1, -1};  // loop indices of the two feature (or boundary) neighbours; a
                              // junction vertex's two curve neighbours (vertex ids)
  std::vector<int> features;  // loop indices of every feature edge (v, loop[i]), ascending
  double error = 0;           // squared distance, mm^2
  // A junction vertex: one polygon per sheet, from one curve neighbour to the other in the order
  // of the sheet's faces (which `faces` lists sheet by sheet), and the sheet's normal.
  std::vector<std::vector<int>> sheets;
  std::vector<Vec3> sheet_normals;
};

bool is_removable(VertexType t) {
  return t == VertexType::simple || t == VertexType::boundary || t == VertexType::interior_edge ||
         t == VertexType::junction;
}

struct Entry {
  double error;
  int v;
  std::uint32_t version;
};
struct IsBefore {  // a total order: the removal order and the result are deterministic
  bool operator()(const Entry& x, const Entry& y) const {
    if (x.error != y.error) return x.error < y.error;
    return x.v < y.v;
  }
};

double squared_distance_to_line(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 d = b - a;
  const double length2 = squared_norm(d);
  if (!(length2 > 0)) return squared_norm(p - a);
  return squared_norm(cross(p - a, d)) / length2;
}

class ProDecimator {
 public:
  ProDecimator(Mesh& mesh, const DecimateParams& params, ErrorBound* bound)
      : mesh_(mesh),
        params_(params),
        bound_(bound),
        cos_feature_(std::cos(params.feature_angle * pi / 180.0)),
        version_(mesh.n_vertices(), 0),
        is_refused_by_bound_(mesh.n_vertices(), 0) {
    Vec3 low{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity()};
    Vec3 high = -1.0 * low;
    for (std::size_t v = 0; v < mesh.n_vertices(); ++v) {
      const Vec3 p = mesh.point(static_cast<int>(v));
      low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
      high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
    }
    // vtkDecimatePro's tolerance: 1e-5 of the bounding box diagonal.
    tolerance_ = mesh.n_vertices() > 0 ? 1e-5 * norm(high - low) : 0.0;
  }

  MethodStats run(std::size_t target_faces, const Progress& progress) {
    std::vector<Entry> entries;
    for (int v = 0; v < static_cast<int>(mesh_.n_vertices()); ++v) {
      if (evaluate(v, star_) && is_removable(star_.type)) entries.push_back({star_.error, v, 0});
    }
    heap_.assign(std::move(entries));
    const std::size_t faces_in = mesh_.n_alive_faces();
    const std::size_t to_remove = faces_in > target_faces ? faces_in - target_faces : 0;
    int split_state = 0;
    while (mesh_.n_alive_faces() > target_faces) {
      if (heap_.empty()) {
        // vtkDecimatePro without PreserveTopology: split the mesh where it is stuck, then go on.
        if (params_.preserve_topology || split_state == 2) break;
        split(++split_state);
        continue;
      }
      const Entry e = heap_.top();
      heap_.pop();
      if (version_[idx(e.v)] != e.version) continue;
      if (!evaluate(e.v, star_) || !is_removable(star_.type)) continue;
      if (!try_remove(e.v, star_)) continue;
      ++stats_.operations;
      if (stats_.operations % 8192 == 0) {
        progress.update(faces_in - mesh_.n_alive_faces(), to_remove);
        // Each removal queues its loop again; drop the stale entries once they are the majority.
        if (heap_.size() > 2 * mesh_.n_vertices()) {
          heap_.filter([this](const Entry& x) { return version_[idx(x.v)] == x.version; });
        }
      }
    }
    progress(1.0);
    return stats_;
  }

 private:
  //! vtkDecimatePro's splitting. State 1: vertices that are corners, interior edges or non-manifold
  //! at the split angle are cut apart along their feature edges (which then open into boundaries),
  //! and the split angle becomes the feature angle. State 2: every vertex that still cannot be
  //! removed (and has an ordered fan) is cut into two halves of it. All vertices are then queued again.
  void split(int state) {
    if (state == 1) cos_feature_ = std::cos(params_.split_angle * pi / 180.0);
    const int n = static_cast<int>(mesh_.n_vertices());
    for (int v = 0; v < n; ++v) {
      if (!evaluate(v, star_) || mesh_.is_locked(v) || star_.loop.empty()) continue;
      if (state == 1 && (star_.type == VertexType::corner || star_.type == VertexType::interior_edge)) {
        split_along_features(v, star_);
      } else if (state == 2 && (is_removable(star_.type) || star_.type == VertexType::corner) &&
                 star_.faces.size() >= 2 && !is_refused_by_bound_[idx(v)]) {
        // Still here although the queue is empty: its removal was refused. (Not when max_error
        // refused it: a split moves nothing, so the bound would refuse the pieces too, and the
        // mesh would only fall apart.)
        split_in_halves(v, star_);
      }
    }
    for (int v = 0; v < static_cast<int>(mesh_.n_vertices()); ++v) {
      if (evaluate(v, star_) && is_removable(star_.type)) heap_.push({star_.error, v, version_[idx(v)]});
    }
  }

  //! Gives each run of faces between two feature edges but the first its own copy of v.
  void split_along_features(int v, const Star& s) {
    const std::size_t n = s.faces.size();
    std::vector<std::size_t> cuts(s.features.begin(), s.features.end());
    if (!s.is_closed) cuts.insert(cuts.begin(), 0);  // the open fan starts at a boundary edge
    if (cuts.size() < 2) return;
    for (std::size_t k = 1; k < cuts.size(); ++k) {
      const std::size_t first = cuts[k], last = k + 1 < cuts.size() ? cuts[k + 1] : (s.is_closed ? cuts[0] + n : n);
      detach(v, s, first, last);
    }
  }

  void split_in_halves(int v, const Star& s) { detach(v, s, s.faces.size() / 2, s.faces.size()); }

  //! Moves star faces first..last-1 (indices modulo the face count) to a new copy of v.
  void detach(int v, const Star& s, std::size_t first, std::size_t last) {
    if (last <= first) return;
    const int copy = mesh_.add_vertex(mesh_.point(v));
    version_.push_back(0);
    is_refused_by_bound_.push_back(is_refused_by_bound_[idx(v)]);
    for (std::size_t i = first; i < last; ++i) mesh_.reattach(s.faces[i % s.faces.size()], v, copy);
    ++version_[idx(v)];
    ++stats_.vertex_splits;
  }

  //! Orders v's star and classifies v. False when v has no faces.
  bool evaluate(int v, Star& s) {
    s.loop.clear();
    s.faces.clear();
    s.features.clear();
    s.type = VertexType::fixed;
    const auto& around = mesh_.faces_of(v);
    if (around.empty()) return false;
    if (static_cast<int>(around.size()) >= params_.max_vertex_degree) return true;
    if (mesh_.is_junction(v)) return evaluate_junction(v, s);
    if (mesh_.is_locked(v)) return true;

    // Each face (v, a, b) continues the loop from a to b.
    pairs_.clear();
    for (int f : around) {
      const auto& t = mesh_.face(f);
      const std::size_t i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      pairs_.push_back({t[(i + 1) % 3], t[(i + 2) % 3], f});
    }
    // A loop start that no face ends at is a boundary; more than one means several fans.
    int start = -1, starts = 0;
    for (const auto& p : pairs_) {
      bool is_end = false;
      for (const auto& q : pairs_) is_end = is_end || q[1] == p[0];
      if (!is_end) {
        ++starts;
        if (start < 0) start = static_cast<int>(&p - pairs_.data());
      }
    }
    if (starts > 1) {
      s.type = VertexType::non_manifold;
      return true;
    }
    s.is_closed = starts == 0;
    std::size_t current = start < 0 ? 0 : static_cast<std::size_t>(start);
    const int first_vertex = pairs_[current][0];
    s.loop.push_back(first_vertex);
    for (std::size_t step = 0; step < pairs_.size(); ++step) {
      s.faces.push_back(pairs_[current][2]);
      const int next_vertex = pairs_[current][1];
      if (next_vertex == first_vertex) break;
      s.loop.push_back(next_vertex);
      std::size_t next = pairs_.size();
      for (std::size_t k = 0; k < pairs_.size(); ++k) {
        if (pairs_[k][0] == next_vertex) next = k;
      }
      if (next == pairs_.size()) break;
      current = next;
    }
    const std::size_t n_loop = s.loop.size();
    const bool closed_ok = s.is_closed && s.faces.size() == around.size() && n_loop == around.size();
    const bool open_ok = !s.is_closed && s.faces.size() == around.size() && n_loop == around.size() + 1;
    sorted_.assign(s.loop.begin(), s.loop.end());
    std::sort(sorted_.begin(), sorted_.end());
    if ((!closed_ok && !open_ok) || std::adjacent_find(sorted_.begin(), sorted_.end()) != sorted_.end()) {
      s.type = VertexType::non_manifold;
      return true;
    }

    // Geometry: normals, the average plane.
    const Vec3 x = mesh_.point(v);
    s.normals.clear();
    s.areas.clear();
    Vec3 normal, centre;
    double area = 0;
    for (std::size_t i = 0; i < s.faces.size(); ++i) {
      const Vec3 a = mesh_.point(s.loop[i]), b = mesh_.point(s.loop[(i + 1) % n_loop]);
      const Vec3 n2 = area_normal(x, a, b);
      const double length = norm(n2);
      s.normals.push_back(length > 0 ? (1.0 / length) * n2 : Vec3{});
      s.areas.push_back(0.5 * length);
      normal = normal + 0.5 * n2;
      centre = centre + (0.5 * length / 3.0) * (x + a + b);
      area += 0.5 * length;
    }
    const double normal_length = norm(normal);
    if (!(area > 0) || !(normal_length > 0)) {
      s.type = VertexType::degenerate;
      return true;
    }
    s.normal = (1.0 / normal_length) * normal;
    s.centre = (1.0 / area) * centre;

    // Feature edges: (v, loop[i]) between faces i - 1 and i.
    int n_features = 0;
    const std::size_t first = s.is_closed ? 0 : 1;
    const std::size_t last = s.is_closed ? n_loop : n_loop - 1;
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t before = (i + s.faces.size() - 1) % s.faces.size();
      if (dot(s.normals[before], s.normals[i]) <= cos_feature_) {
        if (n_features < 2) s.feature[n_features] = static_cast<int>(i);
        s.features.push_back(static_cast<int>(i));
        ++n_features;
      }
    }
    if (!s.is_closed) {
      if (n_features > 0 || !params_.boundary_vertex_deletion) {
        s.type = n_features > 0 ? VertexType::corner : VertexType::fixed;
        return true;
      }
      s.type = VertexType::boundary;
      s.feature[0] = 0;
      s.feature[1] = static_cast<int>(n_loop - 1);
      s.error = squared_distance_to_line(x, mesh_.point(s.loop.front()), mesh_.point(s.loop.back()));
    } else if (n_features <= 1) {  // an edge end is removed as a simple vertex (vtkDecimatePro)
      s.type = VertexType::simple;
      const double d = dot(x - s.centre, s.normal);
      s.error = d * d;
    } else if (n_features == 2) {
      s.type = VertexType::interior_edge;
      s.error =
          squared_distance_to_line(x, mesh_.point(s.loop[idx(s.feature[0])]), mesh_.point(s.loop[idx(s.feature[1])]));
    } else {
      s.type = VertexType::corner;
    }
    return true;
  }

  //! Classifies a vertex on a junction curve of a multi-material surface: removable (type
  //! junction) when it lies inside one curve, i.e. exactly two of its edges are non-manifold (to
  //! its curve neighbours u and w), every other edge has two faces, and its faces make k >= 3
  //! sheets, each a consistently oriented fan of one region pair from u to w with at least two
  //! faces, with at most one feature edge among the sheets' inner edges. Removing it replaces the
  //! curve's two edges by (u, w) and triangulates each sheet's
  //! polygon on its own plane: the curve is decimated as a curve and every sheet stays shared.
  //! The error is the squared distance to the line (u, w), as for a vertex on a feature edge.
  bool evaluate_junction(int v, Star& s) {
    s.sheets.clear();
    s.sheet_normals.clear();
    mesh_.neighbours(v, sorted_);
    int ends[2] = {-1, -1}, n_ends = 0;
    for (int x : sorted_) {
      const int valence = mesh_.edge_valence(v, x);
      if (valence >= 3) {
        if (n_ends == 2) return true;
        ends[n_ends++] = x;
      } else if (valence != 2) {
        return true;
      }
    }
    if (n_ends != 2) return true;
    const auto& around = mesh_.faces_of(v);
    pairs_.clear();
    for (int f : around) {
      const auto& t = mesh_.face(f);
      const std::size_t i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      pairs_.push_back({t[(i + 1) % 3], t[(i + 2) % 3], f});
    }
    const auto is_end = [&ends](int x) { return x == ends[0] || x == ends[1]; };
    const Vec3 x = mesh_.point(v);
    visited_.assign(pairs_.size(), 0);
    int creases = 0;  // feature edges inside the sheets
    for (std::size_t first = 0; first < pairs_.size(); ++first) {
      if (!is_end(pairs_[first][0])) continue;
      std::vector<int> polygon = {pairs_[first][0]};
      const std::uint64_t label = mesh_.label(pairs_[first][2]);
      Vec3 normal, previous;
      for (std::size_t current = first;;) {
        if (visited_[current]) return true;
        visited_[current] = 1;
        const auto& t = pairs_[current];
        if (mesh_.label(t[2]) != label) return true;
        const Vec3 n2 = area_normal(x, mesh_.point(t[0]), mesh_.point(t[1]));
        const double n_length = norm(n2);
        const Vec3 unit = n_length > 0 ? (1.0 / n_length) * n2 : Vec3{};
        if (current != first && dot(previous, unit) <= cos_feature_) ++creases;
        previous = unit;
        normal = normal + n2;
        s.faces.push_back(t[2]);
        polygon.push_back(t[1]);
        if (is_end(t[1])) break;
        current = pairs_.size();
        for (std::size_t k = 0; k < pairs_.size(); ++k)
          if (pairs_[k][0] == t[1]) current = k;
        if (current == pairs_.size()) return true;  // the sheet's orientation turns: not a fan
      }
      if (polygon.back() == polygon.front() || polygon.size() < 3) return true;  // a loop, or one face
      const double length = norm(normal);
      if (!(length > 0)) return true;
      s.sheets.push_back(std::move(polygon));
      s.sheet_normals.push_back((1.0 / length) * normal);
    }
    // A curve's corner (creases off it on two sheets, like a box corner cut by an interface) stays,
    // as a corner does on one material; one crease ends there as an edge ends at a simple vertex.
    if (s.faces.size() != around.size() || s.sheets.size() < 3 || creases > 1) return true;
    s.loop = {ends[0], ends[1]};
    for (const auto& polygon : s.sheets) s.loop.insert(s.loop.end(), polygon.begin() + 1, polygon.end() - 1);
    s.type = VertexType::junction;
    s.feature[0] = ends[0];
    s.feature[1] = ends[1];
    s.error = squared_distance_to_line(x, mesh_.point(ends[0]), mesh_.point(ends[1]));
    return true;
  }

  //! Appends to triangles_ a triangulation of polygon `poly` (vertex ids, in loop order) by
  //! recursive split planes along `normal`. False when some sub-polygon has no acceptable split.
  bool triangulate(const std::vector<int>& poly, Vec3 normal) {
    const std::size_t m = poly.size();
    if (m < 3) return true;
    if (m == 3) {
      const Vec3 n2 = area_normal(mesh_.point(poly[0]), mesh_.point(poly[1]), mesh_.point(poly[2]));
      if (!(dot(n2, normal) > 0)) return false;  // would face against the surface
      triangles_.push_back({poly[0], poly[1], poly[2]});
      return true;
    }
    double best_aspect = -1;
    std::size_t best_i = 0, best_j = 0;
    for (std::size_t i = 0; i + 2 < m; ++i) {
      for (std::size_t j = i + 2; j < m; ++j) {
        if (i == 0 && j == m - 1) continue;  // neighbours on the polygon
        const double aspect = split_aspect(poly, i, j, normal);
        if (aspect > best_aspect && mesh_.edge_valence(poly[i], poly[j]) == 0) {
          best_aspect = aspect;
          best_i = i;
          best_j = j;
        }
      }
    }
    if (best_aspect < params_.min_split_aspect) return false;
    std::vector<int> first(poly.begin() + static_cast<std::ptrdiff_t>(best_i),
                           poly.begin() + static_cast<std::ptrdiff_t>(best_j) + 1);
    std::vector<int> second(poly.begin() + static_cast<std::ptrdiff_t>(best_j), poly.end());
    second.insert(second.end(), poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(best_i) + 1);
    return triangulate(first, normal) && triangulate(second, normal);
  }

  //! The aspect ratio of the split of `poly` along (i, j): the smallest distance of another polygon
  //! vertex to the split plane over the split line's length; -1 unless the plane separates the two
  //! halves cleanly (each on its own side, none within the tolerance).
  double split_aspect(const std::vector<int>& poly, std::size_t i, std::size_t j, Vec3 normal) const {
    const Vec3 p = mesh_.point(poly[i]);
    const Vec3 line = mesh_.point(poly[j]) - p;
    const double length = norm(line);
    const Vec3 n2 = cross(line, normal);
    const double n_length = norm(n2);
    if (!(length > 0) || !(n_length > 0)) return -1;
    const Vec3 n = (1.0 / n_length) * n2;
    double nearest = std::numeric_limits<double>::infinity();
    int side = 0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      if (k == i || k == j) continue;
      const double d = dot(n, mesh_.point(poly[k]) - p);
      if (std::abs(d) <= tolerance_) return -1;
      const int expected = (k > i && k < j) ? 1 : -1;  // first half on one side, second on the other
      const int actual = d > 0 ? 1 : -1;
      if (side == 0) side = actual * expected;
      if (actual * expected != side) return -1;
      nearest = std::min(nearest, std::abs(d));
    }
    return nearest / length;
  }

  //! Area-weighted unit normal of the star faces first..last-1 (indices modulo the face count).
  Vec3 half_normal(const Star& s, std::size_t first, std::size_t last) const {
    Vec3 sum;
    const std::size_t n = s.faces.size();
    for (std::size_t i = first; i != last; i = (i + 1) % n) sum = sum + s.areas[i] * s.normals[i];
    const double length = norm(sum);
    return length > 0 ? (1.0 / length) * sum : s.normal;
  }

  bool try_remove(int v, const Star& s) {
    triangles_.clear();
    const std::size_t n = s.loop.size();
    origins_.clear();
    if (s.type == VertexType::junction) {
      if (mesh_.edge_valence(s.feature[0], s.feature[1]) != 0) return false;
      std::size_t first_face = 0;
      for (std::size_t k = 0; k < s.sheets.size(); ++k) {
        if (!triangulate(s.sheets[k], s.sheet_normals[k])) return false;
        origins_.resize(triangles_.size(), mesh_.origin(s.faces[first_face]));
        first_face += s.sheets[k].size() - 1;
      }
      if (triangles_.size() + s.sheets.size() != s.faces.size()) return false;
    } else if (s.type == VertexType::simple) {
      if (!triangulate(s.loop, s.normal)) return false;
    } else if (s.type == VertexType::interior_edge) {
      // The feature line is the first split: each side is triangulated on its own plane.
      const std::size_t f0 = idx(s.feature[0]), f1 = idx(s.feature[1]);
      const bool is_loop_edge = f1 == f0 + 1 || (f0 == 0 && f1 == n - 1);
      if (!is_loop_edge && mesh_.edge_valence(s.loop[f0], s.loop[f1]) != 0) return false;
      poly_.assign(s.loop.begin() + static_cast<std::ptrdiff_t>(f0),
                   s.loop.begin() + static_cast<std::ptrdiff_t>(f1) + 1);
      if (!triangulate(poly_, half_normal(s, f0, f1))) return false;
      poly_.assign(s.loop.begin() + static_cast<std::ptrdiff_t>(f1), s.loop.end());
      poly_.insert(poly_.end(), s.loop.begin(), s.loop.begin() + static_cast<std::ptrdiff_t>(f0) + 1);
      if (!triangulate(poly_, half_normal(s, f1, f0))) return false;
    } else {  // boundary: the rim is straightened by the new edge loop.back() - loop.front()
      if (n == 2) {
        // A single face goes; its inner edge becomes boundary, so it must have had another face.
        if (mesh_.edge_valence(s.loop[0], s.loop[1]) != 2) return false;
      } else {
        if (mesh_.edge_valence(s.loop.front(), s.loop.back()) != 0) return false;
        if (!triangulate(s.loop, s.normal)) return false;
      }
    }
    if (s.type != VertexType::junction && triangles_.size() + (s.is_closed ? 2 : 1) != s.faces.size())
      return false;  // guards the recursion

    if (bound_) {
      new_geometry_.clear();
      for (const auto& t : triangles_)
        new_geometry_.push_back({mesh_.point(t[0]), mesh_.point(t[1]), mesh_.point(t[2])});
      if (!bound_->allows(s.faces, new_geometry_)) {
        ++stats_.refused_by_error;
        is_refused_by_bound_[idx(v)] = 1;
        return false;
      }
    }

    // New faces carry the region of the faces they replace: one origin, or one per sheet.
    origins_.resize(triangles_.size(), mesh_.origin(s.faces.front()));
    for (int f : s.faces) mesh_.remove_face(f);
    new_ids_.clear();
    for (std::size_t i = 0; i < triangles_.size(); ++i) {
      const int id = mesh_.add_face(triangles_[i], s.faces[i]);
      mesh_.set_origin(id, origins_[i]);
      new_ids_.push_back(id);
    }
    if (bound_) bound_->commit(new_ids_);
    if (s.type == VertexType::junction) ++stats_.junction_removals;
    ++version_[idx(v)];
    // The loop's vertices have new stars: evaluate them again.
    loop_copy_ = s.loop;
    for (int w : loop_copy_) {
      ++version_[idx(w)];
      if (evaluate(w, other_) && is_removable(other_.type)) heap_.push({other_.error, w, version_[idx(w)]});
    }
    return true;
  }

  Mesh& mesh_;
  const DecimateParams& params_;
  ErrorBound* bound_;
  double cos_feature_;
  double tolerance_ = 0;
  std::vector<std::uint32_t> version_;
  std::vector<std::uint8_t> is_refused_by_bound_;  // the last removal attempt failed on max_error
  QuaternaryHeap<Entry, IsBefore> heap_;
  MethodStats stats_;
  // Scratch.
  Star star_, other_;
  std::vector<std::array<int, 3>> pairs_;
  std::vector<int> sorted_, poly_, new_ids_, loop_copy_, origins_;
  std::vector<char> visited_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Triangle> new_geometry_;
};

}  // namespace

MethodStats decimate_pro(Mesh& mesh, std::size_t target_faces, const DecimateParams& params, ErrorBound* bound,
                         const Progress& progress) {
  ProDecimator decimator(mesh, params, bound);
  return decimator.run(target_faces, progress);
}

}  // namespace core::decimation
