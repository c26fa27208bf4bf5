// The CGAL part of the surface repair: Polygon_mesh_processing on a Surface_mesh. Kept in one
// translation unit so the heavy headers compile once.
#include "libcore/surface/surface_repair_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <array>
#include <cstdint>
#include <functional>
#include <iterator>
#include <map>
#include <tuple>
#include <utility>
#include <set>
#include <string>

#include "libcore/errors.h"
#include "libcore/surface/self_intersections.h"

namespace core {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Face = Mesh::Face_index;
using Halfedge = Mesh::Halfedge_index;
using Vertex = Mesh::Vertex_index;

// Counts what orient_polygon_soup does: reversed polygons (tracked per polygon) and duplicated points.
struct OrientVisitor : PMP::Default_orientation_visitor {
  std::vector<char>* reversed = nullptr;
  std::size_t* duplicated = nullptr;
  void polygon_orientation_reversed(std::size_t p) { (*reversed)[p] ^= 1; }
  void duplicated_vertex(std::size_t, std::size_t) { ++*duplicated; }
};

Vec3 vec_of(const Point& p) { return {p.x(), p.y(), p.z()}; }

std::array<Vertex, 3> face_vertices(const Mesh& mesh, Face f) {
  std::array<Vertex, 3> v;
  std::size_t i = 0;
  for (Vertex w : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
    if (i < 3) v[i] = w;
    ++i;
  }
  return v;
}

// check_surface's rule for a pair PMP found: coincident copies of a vertex (split non-manifold
// vertices) count as shared, so touching tips are not an intersection. True = not an intersection.
struct NotAnIntersection {
  const Mesh* mesh;
  bool operator()(const std::pair<Face, Face>& pair) const {
    const auto va = face_vertices(*mesh, pair.first), vb = face_vertices(*mesh, pair.second);
    std::array<Vec3, 3> a, b;
    std::array<int, 3> ia, ib;
    for (std::size_t i = 0; i < 3; ++i) {
      a[i] = vec_of(mesh->point(va[i]));
      b[i] = vec_of(mesh->point(vb[i]));
      ia[i] = static_cast<int>(static_cast<std::size_t>(va[i]));
      ib[i] = static_cast<int>(static_cast<std::size_t>(vb[i]));
    }
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t i = 0; i < 3; ++i)
        if (b[j] == a[i]) ib[j] = ia[i];
    if (pair.first == pair.second) return false;  // PMP's mark of a degenerate face: keep it
    return !triangles_intersect(a, ia, b, ib);
  }
};

std::vector<std::pair<Face, Face>> intersecting_pairs(const Mesh& mesh) {
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(faces(mesh), mesh, CGAL::filter_output_iterator(std::back_inserter(pairs), NotAnIntersection{&mesh}));
  return pairs;
}

std::size_t count_intersections(const Mesh& mesh) { return intersecting_pairs(mesh).size(); }

// V - E + F and the number of connected components: what a local repair must not change.
std::pair<long, std::size_t> topology_of(Mesh& mesh) {
  const long euler = static_cast<long>(mesh.number_of_vertices()) - static_cast<long>(mesh.number_of_edges()) +
                     static_cast<long>(mesh.number_of_faces());
  auto component = mesh.add_property_map<Face, std::size_t>("f:topology_component", 0).first;
  const std::size_t n = PMP::connected_components(mesh, component);
  mesh.remove_property_map(component);
  return {euler, n};
}

// One attempt of the fallback on a copy of `mesh`: the faces of the intersecting `pairs` and `rings`
// rings of faces around them are removed, and every hole this opens is refilled by
// PMP::triangulate_refine_and_fair_hole (the patch follows the curvature around it, so it does not
// cut the surface again as a flat patch might; plain triangulate_and_refine_hole when fairing
// fails). The attempt counts only if every hole closed, the shells stayed (a region cut through a
// thin bridge would otherwise close as two shells), V - E + F did not fall (it rises by 2 when a
// refill closes a handle where the surface touched itself: counted in `handles_removed`), no vertex
// became non-manifold, and at most `pairs_left` intersecting pairs remain (those of the other
// clusters). too_large when the region grew past `limit` faces.
enum class Attempt { repaired, failed, too_large };

Attempt remove_and_refill_once(const Mesh& mesh, const std::pair<long, std::size_t>& topology,
                               const std::vector<std::pair<Face, Face>>& pairs, std::size_t pairs_left, int rings,
                               double limit, Mesh& result, std::size_t& removed, std::size_t& added,
                               std::size_t& handles_removed) {
  std::set<Face> doomed;
  for (const auto& [a, b] : pairs) {
    doomed.insert(a);
    doomed.insert(b);
  }
  for (int ring = 0; ring < rings; ++ring) {
    std::set<Face> grown = doomed;
    for (Face f : doomed)
      for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        for (Face g : CGAL::faces_around_target(mesh.halfedge(v), mesh))
          if (g != Mesh::null_face()) grown.insert(g);
    doomed = std::move(grown);
  }
  if (static_cast<double>(doomed.size()) > limit) return Attempt::too_large;
  result = mesh;  // indices are kept by the copy (garbage was collected before)
  std::vector<Halfedge> sides;
  for (Face f : doomed)
    for (Halfedge h : CGAL::halfedges_around_face(result.halfedge(f), result)) sides.push_back(h);
  for (Face f : doomed) CGAL::Euler::remove_face(result.halfedge(f), result);
  // (Halfedges of removed elements stay addressable until collect_garbage(), so `sides` is safe.)
  removed = doomed.size();
  added = 0;
  std::set<Halfedge> visited;
  for (Halfedge h : sides) {
    if (result.is_removed(h) || !result.is_border(h) || visited.count(h)) continue;
    for (Halfedge g : CGAL::halfedges_around_face(h, result)) visited.insert(g);
    std::vector<Face> patch;
    std::vector<Vertex> new_vertices;
    const bool is_faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(result, h, std::back_inserter(patch),
                                                                             std::back_inserter(new_vertices)));
    if (!is_faired && patch.empty())
      PMP::triangulate_and_refine_hole(result, h, std::back_inserter(patch), std::back_inserter(new_vertices));
    if (patch.empty()) return Attempt::failed;
    added += patch.size();
  }
  result.collect_garbage();
  const auto borders = [](const Mesh& m) {
    std::size_t n = 0;
    for (Halfedge h : m.halfedges()) n += m.is_border(h) ? 1 : 0;
    return n;
  };
  if (borders(result) > borders(mesh)) return Attempt::failed;
  std::vector<Halfedge> pinched;
  PMP::non_manifold_vertices(result, std::back_inserter(pinched));
  const auto after = topology_of(result);
  if (!pinched.empty() || after.second != topology.second || after.first < topology.first) return Attempt::failed;
  handles_removed = static_cast<std::size_t>((after.first - topology.first) / 2);
  return count_intersections(result) <= pairs_left ? Attempt::repaired : Attempt::failed;
}

// Groups of intersecting faces, each repaired on its own (one that cannot be must not hold back
// the others): faces of a pair, and faces of pairs sharing a vertex, are in one cluster. Numbered
// by their lowest face, in the face property "f:cluster" (-1 elsewhere), which follows the faces
// through copies and garbage collection. Returns the number of clusters.
int mark_clusters(Mesh& mesh, const std::vector<std::pair<Face, Face>>& pairs) {
  std::map<Face, Face> parent;
  std::function<Face(Face)> root = [&](Face f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  auto join = [&](Face a, Face b) {
    a = root(a), b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (const auto& [a, b] : pairs) parent.emplace(a, a), parent.emplace(b, b);
  for (const auto& [a, b] : pairs) join(a, b);
  for (const auto& entry : parent) {
    const Face f = entry.first;
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      for (Face g : CGAL::faces_around_target(mesh.halfedge(v), mesh))
        if (g != Mesh::null_face() && parent.count(g)) join(f, g);
  }
  auto cluster = mesh.add_property_map<Face, int>("f:cluster", -1).first;
  std::map<Face, int> number;  // roots in ascending order: the lowest face of each cluster
  for (const auto& entry : parent) {
    const Face r = root(entry.first);
    const auto it = number.emplace(r, static_cast<int>(number.size())).first;
    cluster[entry.first] = it->second;
  }
  return static_cast<int>(number.size());
}

// What PMP's experimental removal leaves, cluster by cluster: attempts with 0, 1, 2, ... `max_rings`
// rings around the cluster's intersecting faces, each on the mesh as it was, until one removes the
// cluster's intersections. An attempt that would bring the faces removed in all to more than
// `budget` of the faces is not made: that is no longer a local repair (two interpenetrating shells
// would be deleted whole), and those intersections are left to be reported. At most `max_attempts`
// attempts, as each checks the whole mesh again.
void remove_and_refill(Mesh& mesh, int max_rings, double budget, RepairReport& report) {
  constexpr int max_attempts = 64;
  auto pairs = intersecting_pairs(mesh);
  if (pairs.empty()) return;
  const double limit = budget * static_cast<double>(mesh.number_of_faces());
  double spent = 0;
  auto topology = topology_of(mesh);
  const int clusters = mark_clusters(mesh, pairs);
  int attempts = 0;
  for (int k = 0; k < clusters && attempts < max_attempts && !pairs.empty(); ++k) {
    const auto cluster = mesh.property_map<Face, int>("f:cluster").first;
    std::vector<std::pair<Face, Face>> mine;
    for (const auto& pair : pairs)
      if (cluster[pair.first] == k || cluster[pair.second] == k) mine.push_back(pair);
    if (mine.empty()) continue;  // gone with an earlier cluster's repair
    for (int rings = 0; rings <= max_rings && attempts < max_attempts; ++rings, ++attempts) {
      Mesh result;
      std::size_t removed = 0, added = 0, handles = 0;
      const Attempt attempt = remove_and_refill_once(mesh, topology, mine, pairs.size() - mine.size(), rings,
                                                     limit - spent, result, removed, added, handles);
      if (attempt == Attempt::too_large) break;
      if (attempt == Attempt::repaired) {
        mesh = std::move(result);
        spent += static_cast<double>(removed);
        report.refill_removed_faces += removed;
        report.refill_added_faces += added;
        report.refill_rings = std::max(report.refill_rings, rings);
        report.refill_handles_removed += handles;
        topology = topology_of(mesh);
        pairs = intersecting_pairs(mesh);
        break;
      }
    }
  }
  auto cluster = mesh.property_map<Face, int>("f:cluster").first;
  mesh.remove_property_map(cluster);
}

}  // namespace

void repair_with_cgal(SurfaceMesh& input, std::vector<int>& source, std::vector<char>& is_reversed,
                      const RepairParams& params, RepairReport& report) {
  // Step 4: a consistent orientation of the soup, splitting what cannot be manifold.
  // Only the points faces use, in their order: polygon_soup_to_polygon_mesh drops the others, which
  // would shift the vertex numbering the face-order check below relies on.
  std::vector<std::size_t> point_of(input.points.size(), SIZE_MAX);
  for (const auto& t : input.triangles)
    for (int v : t) point_of[static_cast<std::size_t>(v)] = 0;
  std::vector<Point> points;
  for (std::size_t v = 0; v < input.points.size(); ++v)
    if (point_of[v] != SIZE_MAX) {
      point_of[v] = points.size();
      points.emplace_back(input.points[v].x, input.points[v].y, input.points[v].z);
    }
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(input.triangles.size());
  for (const auto& t : input.triangles)
    polygons.push_back({point_of[static_cast<std::size_t>(t[0])], point_of[static_cast<std::size_t>(t[1])],
                        point_of[static_cast<std::size_t>(t[2])]});
  std::vector<char> reversed(polygons.size(), 0);
  std::size_t duplicated = 0;
  OrientVisitor visitor;
  visitor.reversed = &reversed;
  visitor.duplicated = &duplicated;
  PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw ProcessingError("the oriented surface is not a valid halfedge mesh");
  Mesh mesh;
  // Fresh indices for new elements, so their properties start at the defaults below.
  mesh.set_recycle_garbage(false);
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (mesh.number_of_faces() != polygons.size())
    throw ProcessingError("the oriented surface lost faces when made into a halfedge mesh");
  auto face_source = mesh.add_property_map<Face, int>("f:source", -1).first;
  auto face_flipped = mesh.add_property_map<Face, char>("f:flipped", 0).first;
  {
    // polygon_soup_to_polygon_mesh adds faces in polygon order; checked, since the sources rely on it.
    std::size_t i = 0;
    for (Face f : mesh.faces()) {
      const auto v = face_vertices(mesh, f);
      bool is_same = false;
      for (std::size_t r = 0; r < 3 && !is_same; ++r)
        is_same = static_cast<std::size_t>(v[r]) == polygons[i][0] && static_cast<std::size_t>(v[(r + 1) % 3]) == polygons[i][1] &&
                  static_cast<std::size_t>(v[(r + 2) % 3]) == polygons[i][2];
      if (!is_same) throw ProcessingError("the halfedge mesh does not keep the order of the faces");
      face_source[f] = source[i];
      face_flipped[f] = reversed[i];
      ++i;
    }
  }
  report.non_manifold_vertices = duplicated + PMP::duplicate_non_manifold_vertices(mesh);

  // Step 5.
  report.stitched_edges = PMP::stitch_borders(mesh);

  // Step 6.
  for (Face f : mesh.faces()) report.degenerate_faces += PMP::is_degenerate_triangle_face(f, mesh) ? 1 : 0;
  if (report.degenerate_faces > 0) PMP::remove_degenerate_faces(mesh);
  // PMP functions index faces and vertices by their raw index: removed elements must go first.
  mesh.collect_garbage();

  // Step 7: small holes, in the order of their border halfedges.
  std::vector<Halfedge> cycles;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(cycles));
  for (Halfedge h : cycles) {
    std::size_t edges = 0;
    for (Halfedge g : CGAL::halfedges_around_face(h, mesh)) {
      (void)g;
      ++edges;
    }
    if (params.max_hole_edges <= 0 || edges > static_cast<std::size_t>(params.max_hole_edges)) {
      ++report.holes_left;
      continue;
    }
    std::vector<Face> patch;
    std::vector<Vertex> added;
    PMP::triangulate_and_refine_hole(mesh, h, std::back_inserter(patch), std::back_inserter(added));
    if (patch.empty()) {
      ++report.holes_left;
    } else {
      ++report.holes_filled;
      report.hole_faces += patch.size();
    }
  }

  // Step 8, by check_surface's rule.
  report.self_intersections_before = count_intersections(mesh);
  if (params.remove_self_intersections && report.self_intersections_before > 0) {
    // PMP's experimental removal can delete most of a shell that another one passes through; its
    // result is kept only if it removed at most `budget` of the faces, else the mesh is restored.
    constexpr double budget = 0.05;
    auto is_old = mesh.add_property_map<Face, char>("f:old", 0).first;
    for (Face f : mesh.faces()) is_old[f] = 1;
    const std::size_t faces_before = mesh.number_of_faces();
    Mesh saved = mesh;
    PMP::experimental::remove_self_intersections(mesh, CGAL::parameters::filter(NotAnIntersection{&mesh}));
    mesh.collect_garbage();
    std::size_t old_left = 0;
    for (Face f : mesh.faces()) old_left += is_old[f] ? 1 : 0;
    if (static_cast<double>(faces_before - old_left) > budget * static_cast<double>(faces_before)) {
      mesh = std::move(saved);
      report.self_intersection_removal_undone = true;
    } else {
      report.pmp_removed_faces = faces_before - old_left;
      report.pmp_added_faces = mesh.number_of_faces() - old_left;
    }
    auto old_map = mesh.property_map<Face, char>("f:old").first;
    mesh.remove_property_map(old_map);
    if (count_intersections(mesh) > 0) remove_and_refill(mesh, 6, budget, report);
    mesh.collect_garbage();
    report.self_intersections_removed = count_intersections(mesh) == 0;
  }
  // The mesh may have been replaced: the property handles are fetched again.
  face_source = mesh.property_map<Face, int>("f:source").first;
  face_flipped = mesh.property_map<Face, char>("f:flipped").first;

  // Step 9: outward, when closed (PMP's precondition); faces turned are compared by their corners.
  // (PMP reads its first component unchecked: an empty mesh would crash it.)
  if (mesh.number_of_faces() > 0 && CGAL::is_closed(mesh) && CGAL::is_triangle_mesh(mesh)) {
    std::vector<Face> order(mesh.faces().begin(), mesh.faces().end());
    std::vector<std::array<Vertex, 3>> before;
    before.reserve(order.size());
    for (Face f : order) before.push_back(face_vertices(mesh, f));
    PMP::orient_to_bound_a_volume(mesh);
    auto component = mesh.add_property_map<Face, std::size_t>("f:component", 0).first;
    const std::size_t n_components = PMP::connected_components(mesh, component);
    std::vector<char> is_turned(n_components, 0);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto after = face_vertices(mesh, order[k]);
      const auto& b = before[k];
      const bool is_same = (after[0] == b[0] && after[1] == b[1]) || (after[0] == b[1] && after[1] == b[2]) ||
                           (after[0] == b[2] && after[1] == b[0]);
      if (is_same) continue;
      face_flipped[order[k]] ^= 1;
      is_turned[component[order[k]]] = 1;  // whole shells turn at once
    }
    for (char t : is_turned) report.reoriented_shells += t ? 1 : 0;
    mesh.remove_property_map(component);
  }

  // Back to a SurfaceMesh, in index order (removed elements skipped).
  SurfaceMesh out;
  std::vector<int> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (Vertex v : mesh.vertices()) {
    index[static_cast<std::size_t>(v)] = static_cast<int>(out.points.size());
    out.points.push_back(vec_of(mesh.point(v)));
  }
  source.clear();
  is_reversed.clear();
  for (Face f : mesh.faces()) {
    const auto v = face_vertices(mesh, f);
    out.triangles.push_back({index[static_cast<std::size_t>(v[0])], index[static_cast<std::size_t>(v[1])],
                             index[static_cast<std::size_t>(v[2])]});
    source.push_back(face_source[f]);
    is_reversed.push_back(face_flipped[f]);
  }
  input.points = std::move(out.points);
  input.triangles = std::move(out.triangles);
}

}  // namespace core
