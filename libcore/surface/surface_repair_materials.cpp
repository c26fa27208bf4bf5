#include "libcore/surface/surface_repair_materials.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "libcore/surface/surface_repair.h"

namespace core {
namespace {

// Keeps the faces with keep[f] (and their labels), in order.
void keep_faces(SurfaceMesh& mesh, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!keep[f]) continue;
    mesh.triangles[out] = mesh.triangles[f];
    mesh.region[out] = mesh.region[f];
    mesh.region2[out] = mesh.region2[f];
    ++out;
  }
  mesh.triangles.resize(out);
  mesh.region.resize(out);
  mesh.region2.resize(out);
}

void turn_over(SurfaceMesh& mesh, std::size_t f) { std::swap(mesh.triangles[f][1], mesh.triangles[f][2]); }

// Step 3: a repeat of an earlier face that is the same interface goes.
void remove_repeats(SurfaceMesh& mesh, MaterialRepairReport& report) {
  std::vector<std::pair<std::array<int, 3>, std::size_t>> keyed;
  keyed.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    std::array<int, 3> k = mesh.triangles[f];
    std::sort(k.begin(), k.end());
    keyed.push_back({k, f});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<char> keep(mesh.triangles.size(), 1);
  // Whether faces f and g (same corners) are one interface: the same cyclic order and labels, or
  // the opposite order with the labels swapped.
  const auto same_interface = [&mesh](std::size_t f, std::size_t g) {
    const auto& a = mesh.triangles[f];
    const auto& b = mesh.triangles[g];
    const std::size_t i = static_cast<std::size_t>(std::find(b.begin(), b.end(), a[0]) - b.begin());
    const bool is_same_order = b[(i + 1) % 3] == a[1];
    return is_same_order ? mesh.region[f] == mesh.region[g] && mesh.region2[f] == mesh.region2[g]
                         : mesh.region[f] == mesh.region2[g] && mesh.region2[f] == mesh.region[g];
  };
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a + 1;
    while (b < keyed.size() && keyed[b].first == keyed[a].first) ++b;
    for (std::size_t k = a + 1; k < b; ++k) {
      bool is_repeat = false;
      for (std::size_t j = a; j < k && !is_repeat; ++j)
        is_repeat = keep[keyed[j].second] && same_interface(keyed[j].second, keyed[k].second);
      if (is_repeat) {
        keep[keyed[k].second] = 0;
        ++report.duplicate_faces;
      } else {
        ++report.conflicting_repeats;
      }
    }
    a = b;
  }
  keep_faces(mesh, keep);
}

// Step 5: per sheet, the orientation most of its area has.
void orient_sheets(SurfaceMesh& mesh, MaterialRepairReport& report) {
  const std::size_t n = mesh.triangles.size();
  // Edges where exactly two faces meet, both of one label pair: (sorted ends, face).
  std::vector<std::pair<std::array<int, 2>, int>> edges;
  edges.reserve(3 * n);
  for (std::size_t f = 0; f < n; ++f)
    for (int i = 0; i < 3; ++i) {
      const int u = mesh.triangles[f][static_cast<std::size_t>(i)],
                w = mesh.triangles[f][static_cast<std::size_t>((i + 1) % 3)];
      edges.push_back({{std::min(u, w), std::max(u, w)}, static_cast<int>(f)});
    }
  std::sort(edges.begin(), edges.end());
  const auto has_directed = [&mesh](std::size_t f, int u, int w) {
    const auto& t = mesh.triangles[f];
    for (int i = 0; i < 3; ++i)
      if (t[static_cast<std::size_t>(i)] == u && t[static_cast<std::size_t>((i + 1) % 3)] == w) return true;
    return false;
  };
  std::vector<std::pair<std::pair<int, int>, bool>> links;  // (f, g), whether they agree
  for (std::size_t a = 0; a < edges.size();) {
    std::size_t b = a + 1;
    while (b < edges.size() && edges[b].first == edges[a].first) ++b;
    if (b == a + 2) {
      const auto f = static_cast<std::size_t>(edges[a].second), g = static_cast<std::size_t>(edges[a + 1].second);
      const bool is_same = mesh.region[f] == mesh.region[g] && mesh.region2[f] == mesh.region2[g];
      const bool is_swapped = mesh.region[f] == mesh.region2[g] && mesh.region2[f] == mesh.region[g];
      if (is_same || is_swapped) {
        const int u = edges[a].first[0], w = edges[a].first[1];
        // Consistent: with the same labels one face runs u -> w and the other w -> u; with the
        // labels swapped (the same interface written the other way round) both run alike.
        const bool agree = (has_directed(f, u, w) != has_directed(g, u, w)) == is_same;
        links.push_back({{static_cast<int>(f), static_cast<int>(g)}, agree});
      }
    }
    a = b;
  }
  std::vector<std::vector<std::pair<int, bool>>> adjacent(n);
  for (const auto& [fg, agree] : links) {
    adjacent[static_cast<std::size_t>(fg.first)].push_back({fg.second, agree});
    adjacent[static_cast<std::size_t>(fg.second)].push_back({fg.first, agree});
  }
  const auto area = [&mesh](std::size_t f) {
    const auto& t = mesh.triangles[f];
    const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])];
    return norm(
        cross(mesh.points[static_cast<std::size_t>(t[1])] - a, mesh.points[static_cast<std::size_t>(t[2])] - a));
  };
  std::vector<int> side(n, -1);  // 0: as the sheet's first face, 1: turned against it
  std::vector<int> stack, members;
  for (std::size_t start = 0; start < n; ++start) {
    if (side[start] >= 0) continue;
    side[start] = 0;
    stack = {static_cast<int>(start)};
    members.clear();
    double area_side[2] = {0, 0};
    while (!stack.empty()) {
      const auto f = static_cast<std::size_t>(stack.back());
      stack.pop_back();
      members.push_back(static_cast<int>(f));
      area_side[side[f]] += area(f);
      for (const auto& [g, agree] : adjacent[f]) {
        if (side[static_cast<std::size_t>(g)] >= 0) continue;
        side[static_cast<std::size_t>(g)] = agree ? side[f] : 1 - side[f];
        stack.push_back(g);
      }
    }
    // The minority turns over; on a tie the sheet's first face decides.
    const int minority = area_side[1] > area_side[0] ? 0 : 1;
    for (const int f : members)
      if (side[static_cast<std::size_t>(f)] == minority) {
        turn_over(mesh, static_cast<std::size_t>(f));
        ++report.reoriented_faces;
      }
  }
}

}  // namespace

MaterialRepairReport repair_materials(SurfaceMesh& mesh, const MaterialRepairParams& params) {
  MaterialRepairReport report;
  report.vertices_in = mesh.points.size();
  report.triangles_in = mesh.triangles.size();
  mesh.quality.clear();  // per-vertex values cannot follow merged vertices

  // 1. Merge vertices.
  const std::vector<int> representative = merge_representatives(mesh.points, params.merge_distance);
  for (std::size_t v = 0; v < representative.size(); ++v)
    report.merged_vertices += representative[v] != static_cast<int>(v);
  for (auto& t : mesh.triangles)
    for (int& v : t) v = representative[static_cast<std::size_t>(v)];

  // 2. Faces that repeat a vertex.
  std::vector<char> keep(mesh.triangles.size(), 1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) keep[f] = 0, ++report.repeated_vertex_faces;
  }
  keep_faces(mesh, keep);

  // 3. Repeats of one interface.
  remove_repeats(mesh, report);

  // 4. Each sheet one way.
  orient_sheets(mesh, report);

  // Vertices no face uses go; the others keep their order.
  std::vector<int> index(mesh.points.size(), -1);
  for (const auto& t : mesh.triangles)
    for (const int v : t) index[static_cast<std::size_t>(v)] = 0;
  std::vector<Vec3> points;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (index[v] < 0) {
      report.isolated_vertices += representative[v] == static_cast<int>(v) ? 1 : 0;  // merged ones are counted
      continue;
    }
    index[v] = static_cast<int>(points.size());
    points.push_back(mesh.points[v]);
  }
  for (auto& t : mesh.triangles)
    for (int& v : t) v = index[static_cast<std::size_t>(v)];
  mesh.points = std::move(points);
  report.vertices_out = mesh.points.size();
  report.triangles_out = mesh.triangles.size();
  return report;
}

}  // namespace core
