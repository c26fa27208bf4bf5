#include "libcore/surface/surface_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>

#include "libcore/errors.h"
#include "libcore/geometry/triangle_angle.h"
#include "libcore/surface/self_intersections.h"
#include "libcore/surface/shell_nesting.h"
#include "libcore/surface/topology.h"

namespace core {
namespace {


// The listed defects of one kind: the first `limit` only, the count is kept separately.
class DefectList {
 public:
  explicit DefectList(std::size_t limit) : limit_(limit) {}
  bool wants_more() const { return list_.size() < limit_; }
  void add(SurfaceDefect d) {
    if (wants_more()) list_.push_back(std::move(d));
  }
  std::vector<SurfaceDefect>& list() { return list_; }

 private:
  std::size_t limit_;
  std::vector<SurfaceDefect> list_;
};

Vec3 centroid(const SurfaceMesh& mesh, int f) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
  return (1.0 / 3.0) * (mesh.points[static_cast<std::size_t>(t[0])] + mesh.points[static_cast<std::size_t>(t[1])] +
                        mesh.points[static_cast<std::size_t>(t[2])]);
}

// The smallest interior angle of a face, degrees.
double min_angle(const SurfaceMesh& mesh, int f) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
  return smallest_triangle_angle(mesh.points[static_cast<std::size_t>(t[0])], mesh.points[static_cast<std::size_t>(t[1])],
                                 mesh.points[static_cast<std::size_t>(t[2])]);
}

// Per vertex, the lowest index at exactly the same coordinates (itself when unique).
std::vector<int> coincident_representatives(const SurfaceMesh& mesh) {
  std::vector<int> order(mesh.points.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&mesh](int v) {
    const Vec3& p = mesh.points[static_cast<std::size_t>(v)];
    return std::make_tuple(p.x, p.y, p.z, v);
  };
  std::sort(order.begin(), order.end(), [&key](int a, int b) { return key(a) < key(b); });
  std::vector<int> same(mesh.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int v = order[i];
    const bool is_copy = i > 0 && mesh.points[static_cast<std::size_t>(order[i - 1])] == mesh.points[static_cast<std::size_t>(v)];
    same[static_cast<std::size_t>(v)] = is_copy ? same[static_cast<std::size_t>(order[i - 1])] : v;
  }
  return same;
}

struct Box {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  void add(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  bool contains(const Box& b) const {
    return b.lo.x >= lo.x && b.lo.y >= lo.y && b.lo.z >= lo.z && b.hi.x <= hi.x && b.hi.y <= hi.y && b.hi.z <= hi.z;
  }
};

// How many other closed shells enclose shell `s`, testing its vertices until one is decided
// (a vertex lying on the other shell is undecided); -1 when none of the first few decides.
int nesting_depth(const SurfaceMesh& mesh, std::size_t s, const std::vector<std::vector<int>>& faces_of_shell,
                  const std::vector<Box>& boxes, const std::vector<char>& is_closed) {
  int depth = 0;
  for (std::size_t other = 0; other < faces_of_shell.size(); ++other) {
    if (other == s || !is_closed[other] || !boxes[other].contains(boxes[s])) continue;
    std::optional<bool> inside;
    const auto& faces = faces_of_shell[s];
    for (std::size_t k = 0; k < std::min<std::size_t>(faces.size(), 4) && !inside; ++k)
      for (int v : mesh.triangles[static_cast<std::size_t>(faces[k])]) {
        inside = is_inside_shell(mesh, faces_of_shell[other], mesh.points[static_cast<std::size_t>(v)]);
        if (inside) break;
      }
    if (!inside) return -1;
    depth += *inside ? 1 : 0;
  }
  return depth;
}

}  // namespace

bool SurfaceCheck::is_clean() const { return summary().empty(); }

std::string SurfaceCheck::summary() const {
  std::string s;
  auto add = [&s](std::size_t n, const char* one, const char* many) {
    if (n == 0) return;
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (triangles == 0) s = "no triangles";
  add(boundary_edges, "boundary edge", "boundary edges");
  add(non_manifold_edges, "non-manifold edge", "non-manifold edges");
  add(non_manifold_vertices, "non-manifold vertex", "non-manifold vertices");
  add(inconsistent_edges, "inconsistently oriented edge", "inconsistently oriented edges");
  add(misoriented_shells, "inside-out shell", "inside-out shells");
  add(self_intersecting_pairs, "self-intersecting pair", "self-intersecting pairs");
  add(degenerate_triangles, "degenerate triangle", "degenerate triangles");
  return s;
}

SurfaceCheck check_surface(const SurfaceMesh& mesh, const SurfaceCheckOptions& options) {
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (!is_finite(mesh.points[v])) throw InputError("vertex " + std::to_string(v) + " has a coordinate that is not finite");
  const SurfaceTopology topology(mesh);  // checks the indices
  const std::size_t n_faces = mesh.triangles.size();

  SurfaceCheck check;
  check.vertices = mesh.points.size();
  check.triangles = n_faces;
  check.euler_characteristic = euler_characteristic(topology);
  const std::size_t limit = options.max_listed;
  DefectList boundary(limit), non_manifold_edge(limit), inconsistent(limit), non_manifold_vertex(limit),
      misoriented(limit), intersecting(limit), degenerate(limit), needle(limit), duplicate_vertex(limit),
      duplicate_triangle(limit), isolated(limit);

  // Edges.
  for (int e = 0; e < static_cast<int>(topology.n_edges()); ++e) {
    const bool is_boundary = topology.is_boundary_edge(e), is_non_manifold = topology.is_non_manifold_edge(e),
               is_inconsistent = topology.is_inconsistent_edge(e);
    if (!is_boundary && !is_non_manifold && !is_inconsistent) continue;
    const auto& ends = topology.edge(e);
    SurfaceDefect d;
    for (int h : topology.edge_half_edges(e)) d.faces.push_back(h / 3);
    d.position = 0.5 * (mesh.points[static_cast<std::size_t>(ends[0])] + mesh.points[static_cast<std::size_t>(ends[1])]);
    d.vertices = {ends[0], ends[1]};
    if (is_boundary) {
      ++check.boundary_edges;
      d.kind = "boundary edge";
      boundary.add(std::move(d));
    } else if (is_non_manifold) {
      ++check.non_manifold_edges;
      d.kind = "non-manifold edge";
      non_manifold_edge.add(std::move(d));
    } else {
      ++check.inconsistent_edges;
      d.kind = "inconsistent edge";
      inconsistent.add(std::move(d));
    }
  }

  // Vertices: isolated, pinched (several fans), coincident with an earlier one.
  const std::vector<int> same = coincident_representatives(mesh);
  for (int v = 0; v < static_cast<int>(mesh.points.size()); ++v) {
    const Vec3& p = mesh.points[static_cast<std::size_t>(v)];
    const auto faces = topology.vertex_faces(v);
    if (faces.empty()) {
      ++check.isolated_vertices;
      isolated.add({"isolated vertex", {}, p, {v}});
    } else if (topology.fan_count(v) > 1) {
      ++check.non_manifold_vertices;
      non_manifold_vertex.add({"non-manifold vertex", std::vector<int>(faces.begin(), faces.end()), p, {v}});
    }
    if (same[static_cast<std::size_t>(v)] != v) {
      ++check.duplicate_vertices;
      duplicate_vertex.add({"duplicate vertex", std::vector<int>(faces.begin(), faces.end()), p, {v, same[static_cast<std::size_t>(v)]}});
    }
  }

  // Faces: zero area (exactly), needles, the smallest angle, repeated vertex triples.
  const std::vector<char> is_degenerate = collinear_faces(mesh);
  check.min_face_angle = n_faces > 0 ? 180.0 : 0.0;
  for (int f = 0; f < static_cast<int>(n_faces); ++f) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
    if (is_degenerate[static_cast<std::size_t>(f)]) {
      ++check.degenerate_triangles;
      check.min_face_angle = 0;
      degenerate.add({"degenerate triangle", {f}, centroid(mesh, f), {t[0], t[1], t[2]}});
      continue;
    }
    const double angle = min_angle(mesh, f);
    check.min_face_angle = std::min(check.min_face_angle, angle);
    if (angle < options.needle_angle) {
      ++check.needle_triangles;
      needle.add({"needle triangle", {f}, centroid(mesh, f), {t[0], t[1], t[2]}});
    }
  }
  {
    std::vector<std::pair<std::array<int, 3>, int>> sorted(n_faces);
    for (std::size_t f = 0; f < n_faces; ++f) {
      auto t = mesh.triangles[f];
      std::sort(t.begin(), t.end());
      sorted[f] = {t, static_cast<int>(f)};
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first) {
        ++check.duplicate_triangles;
        // The earlier face of the group is the first of the run.
        std::size_t first = i - 1;
        while (first > 0 && sorted[first - 1].first == sorted[i].first) --first;
        const auto& t = sorted[i].first;
        duplicate_triangle.add({"duplicate triangle", {sorted[first].second, sorted[i].second},
                                centroid(mesh, sorted[i].second), {t[0], t[1], t[2]}});
      }
  }

  // Shells: counts, genus, signed volume from a reference point near the mesh (less cancellation).
  const Shells shells = face_shells(topology);
  const std::vector<ShellTopology> per_shell = shell_topology(topology, shells);
  check.shells = shells.count;
  Box all;
  for (const Vec3& p : mesh.points) all.add(p);
  const Vec3 origin = mesh.points.empty() ? Vec3{} : 0.5 * (all.lo + all.hi);
  std::vector<double> volume(per_shell.size(), 0.0);
  std::vector<std::vector<int>> faces_of_shell(per_shell.size());
  std::vector<Box> boxes(per_shell.size());
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::size_t s = static_cast<std::size_t>(shells.shell_of_face[f]);
    const auto& t = mesh.triangles[f];
    const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])] - origin, b = mesh.points[static_cast<std::size_t>(t[1])] - origin,
               c = mesh.points[static_cast<std::size_t>(t[2])] - origin;
    volume[s] += dot(a, cross(b, c)) / 6.0;
    faces_of_shell[s].push_back(static_cast<int>(f));
    for (int v : t) boxes[s].add(mesh.points[static_cast<std::size_t>(v)]);
  }
  std::vector<char> is_closed(per_shell.size());
  for (std::size_t s = 0; s < per_shell.size(); ++s) is_closed[s] = per_shell[s].is_closed() ? 1 : 0;
  bool is_every_shell_good = !per_shell.empty();
  int genus = 0;
  for (std::size_t s = 0; s < per_shell.size(); ++s) {
    const ShellTopology& t = per_shell[s];
    ShellSummary summary;
    summary.faces = t.faces;
    summary.first_face = t.first_face;
    summary.is_closed = t.is_closed();
    summary.is_manifold = t.is_manifold();
    summary.genus = t.is_closed() ? t.genus : -1;
    if (summary.is_closed) {
      summary.volume = volume[s];
      summary.depth = nesting_depth(mesh, s, faces_of_shell, boxes, is_closed);
      // Undecided nesting (a shell touching another) is judged as outermost.
      const bool wants_positive = summary.depth <= 0 || summary.depth % 2 == 0;
      summary.is_outward = wants_positive ? volume[s] > 0 : volume[s] < 0;
      if (!summary.is_outward) {
        ++check.misoriented_shells;
        misoriented.add({"misoriented shell", {t.first_face}, centroid(mesh, t.first_face), {}});
      }
    }
    if (summary.genus < 0) is_every_shell_good = false;
    else genus += summary.genus;
    check.shell_list.push_back(summary);
  }
  check.genus = is_every_shell_good ? genus : -1;
  if (check.boundary_edges == 0)
    for (double v : volume) check.enclosed_volume += v;

  // Self-intersections (exact), with coincident vertices counted as shared, degenerate faces left out.
  if (options.find_self_intersections) {
    check.self_intersections_checked = true;
    SelfIntersectionOptions si;
    si.same_vertex = &same;
    si.skip_face = &is_degenerate;
    si.threads = options.threads;
    const auto pairs = find_self_intersections(mesh, si);
    check.self_intersecting_pairs = pairs.size();
    for (const auto& p : pairs) {
      if (!intersecting.wants_more()) break;
      intersecting.add({"self-intersection", {p[0], p[1]}, intersection_point(mesh, p[0], p[1]), {}});
    }
  }

  for (DefectList* list : {&boundary, &non_manifold_edge, &non_manifold_vertex, &inconsistent, &misoriented,
                           &intersecting, &degenerate, &duplicate_triangle, &duplicate_vertex, &needle, &isolated})
    for (auto& d : list->list()) check.defects.push_back(std::move(d));
  return check;
}

}  // namespace core
