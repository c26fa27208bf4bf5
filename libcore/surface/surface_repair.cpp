#include "libcore/surface/surface_repair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <tuple>

#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/surface_repair_cgal.h"
#include "libcore/surface/topology.h"

namespace core {
namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// Union keeping the lower index as root, so the representative of a cluster is its lowest vertex
// whatever order the pairs come in.
void join(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b)
    parent[static_cast<std::size_t>(b)] = a;
  else
    parent[static_cast<std::size_t>(a)] = b;
}

}  // namespace

// Per vertex, the lowest vertex of its cluster: exact duplicates, and chains of vertices at most
// `distance` apart (found through a grid of cells `distance` wide, sorted, so no hashing order).
std::vector<int> merge_representatives(const std::vector<Vec3>& points, double distance) {
  const std::size_t n = points.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto by_position = [&points](int a, int b) {
    const Vec3 &p = points[static_cast<std::size_t>(a)], &q = points[static_cast<std::size_t>(b)];
    return std::tie(p.x, p.y, p.z, a) < std::tie(q.x, q.y, q.z, b);
  };
  std::sort(order.begin(), order.end(), by_position);
  for (std::size_t i = 1; i < n; ++i)
    if (points[static_cast<std::size_t>(order[i])] == points[static_cast<std::size_t>(order[i - 1])])
      join(parent, order[i], order[i - 1]);

  if (distance > 0) {
    using Cell = std::array<long long, 3>;
    auto cell_of = [distance](const Vec3& p) {
      return Cell{static_cast<long long>(std::floor(p.x / distance)),
                  static_cast<long long>(std::floor(p.y / distance)),
                  static_cast<long long>(std::floor(p.z / distance))};
    };
    std::vector<std::pair<Cell, int>> cells(n);
    for (std::size_t v = 0; v < n; ++v) cells[v] = {cell_of(points[v]), static_cast<int>(v)};
    std::sort(cells.begin(), cells.end());
    const double limit = distance * distance;
    for (std::size_t v = 0; v < n; ++v) {
      const Cell c = cell_of(points[v]);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy)
          for (long long dz = -1; dz <= 1; ++dz) {
            const Cell key{c[0] + dx, c[1] + dy, c[2] + dz};
            auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(key, -1));
            for (; it != cells.end() && it->first == key; ++it) {
              const int w = it->second;
              if (w <= static_cast<int>(v)) continue;
              if (squared_norm(points[static_cast<std::size_t>(w)] - points[v]) <= limit)
                join(parent, static_cast<int>(v), w);
            }
          }
    }
  }
  std::vector<int> representative(n);
  for (std::size_t v = 0; v < n; ++v) representative[v] = find_root(parent, static_cast<int>(v));
  return representative;
}

namespace {

// Faces with a non-manifold edge and two free edges: dangling triangles.
std::vector<char> find_fins(const SurfaceMesh& mesh) {
  const SurfaceTopology topology(mesh);
  std::vector<char> is_fin(mesh.triangles.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    int free_edges = 0, non_manifold = 0;
    for (int i = 0; i < 3; ++i) {
      const int e = topology.edge_of(static_cast<int>(3 * f) + i);
      if (e < 0) continue;
      free_edges += topology.is_boundary_edge(e);
      non_manifold += topology.is_non_manifold_edge(e);
    }
    is_fin[f] = non_manifold > 0 && free_edges >= 2;
  }
  return is_fin;
}

std::size_t count_non_manifold_edges(const SurfaceMesh& mesh) {
  const SurfaceTopology topology(mesh);
  std::size_t n = 0;
  for (int e = 0; e < static_cast<int>(topology.n_edges()); ++e) n += topology.is_non_manifold_edge(e);
  return n;
}

// Keeps the faces where `keep` is set (with their sources).
void keep_faces(SurfaceMesh& mesh, std::vector<int>& source, const std::vector<char>& keep) {
  std::size_t k = 0;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    if (keep[f]) {
      mesh.triangles[k] = mesh.triangles[f];
      source[k] = source[f];
      ++k;
    }
  mesh.triangles.resize(k);
  source.resize(k);
}

// Values per output face from its input face; faces without one take the most frequent value of
// their edge neighbours (ties: the smallest), spreading inward one ring per pass.
std::vector<int> carry_labels(const std::vector<int>& input_labels, const std::vector<int>& source,
                              const SurfaceMesh& mesh) {
  constexpr int unknown = std::numeric_limits<int>::min();
  std::vector<int> labels(source.size(), unknown);
  for (std::size_t f = 0; f < source.size(); ++f)
    if (source[f] >= 0) labels[f] = input_labels[static_cast<std::size_t>(source[f])];
  const SurfaceTopology topology(mesh);
  for (bool is_changing = true; is_changing;) {
    is_changing = false;
    const std::vector<int> previous = labels;
    for (std::size_t f = 0; f < labels.size(); ++f) {
      if (previous[f] != unknown) continue;
      std::map<int, int> votes;
      for (int i = 0; i < 3; ++i) {
        const int e = topology.edge_of(static_cast<int>(3 * f) + i);
        if (e < 0) continue;
        for (int h : topology.edge_half_edges(e)) {
          const int g = h / 3;
          if (g != static_cast<int>(f) && previous[static_cast<std::size_t>(g)] != unknown)
            ++votes[previous[static_cast<std::size_t>(g)]];
        }
      }
      if (votes.empty()) continue;
      int best = votes.begin()->first;
      for (const auto& [label, count] : votes)
        if (count > votes[best]) best = label;
      labels[f] = best;
      is_changing = true;
    }
  }
  for (int& l : labels)
    if (l == unknown) l = 0;  // a new shell of its own: no neighbour to take a label from
  return labels;
}

}  // namespace

RepairReport repair_surface(SurfaceMesh& mesh, const RepairParams& params) {
  if (mesh.triangles.empty()) throw InputError("surface has no triangles");
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    if (!is_finite(mesh.points[v]))
      throw InputError("vertex " + std::to_string(v) + " has a coordinate that is not finite");
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " of " +
                         std::to_string(mesh.points.size()));

  RepairReport report;
  report.vertices_in = mesh.points.size();
  report.triangles_in = mesh.triangles.size();
  const std::vector<int> input_region = mesh.region, input_region2 = mesh.region2;

  // Step 1: merge.
  const std::vector<int> representative = merge_representatives(mesh.points, params.merge_distance);
  for (std::size_t v = 0; v < representative.size(); ++v)
    report.merged_vertices += representative[v] != static_cast<int>(v);
  for (auto& t : mesh.triangles)
    for (int& v : t) v = representative[static_cast<std::size_t>(v)];

  // Step 2: faces repeating a vertex, then repeated faces (the first of each vertex set stays).
  std::vector<int> source(mesh.triangles.size());
  std::iota(source.begin(), source.end(), 0);
  {
    std::vector<char> keep(mesh.triangles.size(), 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const auto& t = mesh.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
        keep[f] = 0;
        ++report.repeated_vertex_faces;
      }
    }
    std::vector<std::pair<std::array<int, 3>, std::size_t>> sorted;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (!keep[f]) continue;
      auto t = mesh.triangles[f];
      std::sort(t.begin(), t.end());
      sorted.push_back({t, f});
    }
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 1; i < sorted.size(); ++i)
      if (sorted[i].first == sorted[i - 1].first) {
        keep[sorted[i].second] = 0;
        ++report.duplicate_faces;
      }
    keep_faces(mesh, source, keep);
  }

  // Step 3: fins, until none is left (removing one can expose the next of a chain).
  for (;;) {
    const std::vector<char> is_fin = find_fins(mesh);
    const std::size_t fins = static_cast<std::size_t>(std::count(is_fin.begin(), is_fin.end(), 1));
    if (fins == 0) break;
    report.fin_faces += fins;
    std::vector<char> keep(is_fin.size());
    for (std::size_t f = 0; f < keep.size(); ++f) keep[f] = !is_fin[f];
    keep_faces(mesh, source, keep);
  }
  if (mesh.triangles.empty()) throw ProcessingError("no faces are left after removing degenerate and repeated faces");
  report.non_manifold_edges = count_non_manifold_edges(mesh);
  {
    // Unused from here on: merged copies (counted above) and vertices no face uses (isolated in the
    // input, or freed by removed faces). The CGAL steps leave the latter out.
    std::vector<char> is_used(mesh.points.size(), 0);
    for (const auto& t : mesh.triangles)
      for (int v : t) is_used[static_cast<std::size_t>(v)] = 1;
    const std::size_t unused = static_cast<std::size_t>(std::count(is_used.begin(), is_used.end(), 0));
    report.isolated_vertices = unused - report.merged_vertices;
  }

  // Steps 4-9.
  std::vector<char> is_reversed;
  repair_with_cgal(mesh, source, is_reversed, params, report);
  for (std::size_t f = 0; f < source.size(); ++f) report.reversed_faces += source[f] >= 0 && is_reversed[f];

  // Step 10: unused vertices go (the others keep their order); labels follow their faces.
  {
    std::vector<int> index(mesh.points.size(), -1);
    for (const auto& t : mesh.triangles)
      for (int v : t) index[static_cast<std::size_t>(v)] = 0;
    std::vector<Vec3> used;
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
      if (index[v] == 0) {
        index[v] = static_cast<int>(used.size());
        used.push_back(mesh.points[v]);
      }
    for (auto& t : mesh.triangles)
      for (int& v : t) v = index[static_cast<std::size_t>(v)];
    report.isolated_vertices += mesh.points.size() - used.size();
    mesh.points = std::move(used);
  }
  mesh.region = input_region.empty() ? std::vector<int>{} : carry_labels(input_region, source, mesh);
  mesh.region2 = input_region2.empty() ? std::vector<int>{} : carry_labels(input_region2, source, mesh);
  if (!mesh.quality.empty()) {
    log::warn("per-vertex quality dropped: repaired vertices have no value");
    mesh.quality.clear();
  }

  auto fits_float = [](const Vec3& p) {
    constexpr double most = std::numeric_limits<float>::max();
    return std::abs(p.x) <= most && std::abs(p.y) <= most && std::abs(p.z) <= most;
  };
  if (params.float_coordinates)
    for (Vec3& p : mesh.points)
      if (fits_float(p))
        p = {static_cast<double>(static_cast<float>(p.x)), static_cast<double>(static_cast<float>(p.y)),
             static_cast<double>(static_cast<float>(p.z))};

  report.vertices_out = mesh.points.size();
  report.triangles_out = mesh.triangles.size();
  SurfaceCheckOptions check;
  check.threads = params.threads;
  check.max_listed = 5;
  report.after = check_surface(mesh, check);
  return report;
}

}  // namespace core
