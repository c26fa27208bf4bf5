#include "libcore/surface/degenerate_collapse.h"

#include <algorithm>
#include <limits>

namespace core {

namespace {

// The pieces of a merged vertex's link: the directed edges (from, to, triangle) chained into simple
// cycles (of at least three edges) and paths, each vertex leaving and entering at most once. Returns
// the triangles grouped by piece, or nothing when the edges do not chain that way.
struct LinkEdge {
  int from, to, triangle;
};

bool split_link(std::vector<LinkEdge> edges, std::vector<std::vector<int>>& pieces) {
  pieces.clear();
  std::sort(edges.begin(), edges.end(), [](const LinkEdge& a, const LinkEdge& b) { return a.from < b.from; });
  std::vector<int> ends;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].from == edges[e].to) return false;
    if (e > 0 && edges[e].from == edges[e - 1].from) return false;  // a vertex left twice
    ends.push_back(edges[e].to);
  }
  std::sort(ends.begin(), ends.end());
  if (std::adjacent_find(ends.begin(), ends.end()) != ends.end()) return false;  // entered twice
  auto find_from = [&](int v) -> int {
    const auto it = std::lower_bound(edges.begin(), edges.end(), v, [](const LinkEdge& a, int x) { return a.from < x; });
    return it != edges.end() && it->from == v ? static_cast<int>(it - edges.begin()) : -1;
  };
  std::vector<char> is_used(edges.size(), 0);
  // Paths first, each from its start (a vertex nobody enters), then the cycles.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (is_used[e]) continue;
      if (pass == 0 && std::binary_search(ends.begin(), ends.end(), edges[e].from)) continue;
      std::vector<int> piece;
      int at = static_cast<int>(e);
      while (at >= 0 && !is_used[static_cast<std::size_t>(at)]) {
        is_used[static_cast<std::size_t>(at)] = 1;
        piece.push_back(edges[static_cast<std::size_t>(at)].triangle);
        at = find_from(edges[static_cast<std::size_t>(at)].to);
      }
      if (pass == 1 && piece.size() < 3) return false;  // two triangles back to back
      pieces.push_back(std::move(piece));
    }
  }
  return true;
}

}  // namespace

CollapseResult collapse_coincident_vertices(SurfaceMesh& mesh, std::vector<std::pair<int, std::uint64_t>> coincident) {
  CollapseResult result;
  if (coincident.empty()) return result;
  std::sort(coincident.begin(), coincident.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
  // Groups in key order; group_of[v] = group index or -1.
  std::vector<int> group_of(mesh.points.size(), -1);
  std::vector<std::size_t> group_start;
  for (std::size_t n = 0; n < coincident.size(); ++n) {
    if (n == 0 || coincident[n].second != coincident[n - 1].second) group_start.push_back(n);
    group_of[static_cast<std::size_t>(coincident[n].first)] = static_cast<int>(group_start.size()) - 1;
  }
  group_start.push_back(coincident.size());
  const std::size_t groups = group_start.size() - 1;

  // The triangles touching each group (a triangle may touch several).
  std::vector<std::pair<int, int>> touching;  // (group, triangle)
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      const int g = group_of[static_cast<std::size_t>(tri[static_cast<std::size_t>(c)])];
      if (g >= 0) touching.emplace_back(g, static_cast<int>(t));
    }
  }
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());

  std::vector<char> is_removed(mesh.triangles.size(), 0);
  std::size_t cursor = 0;
  std::vector<int> single, multiple;
  std::vector<LinkEdge> link;
  std::vector<std::vector<int>> pieces;
  for (std::size_t g = 0; g < groups; ++g) {
    single.clear();
    multiple.clear();
    for (; cursor < touching.size() && touching[cursor].first == static_cast<int>(g); ++cursor) {
      const int t = touching[cursor].second;
      if (is_removed[static_cast<std::size_t>(t)]) continue;
      const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
      int inside = 0;
      for (int c = 0; c < 3; ++c) inside += group_of[static_cast<std::size_t>(tri[static_cast<std::size_t>(c)])] == static_cast<int>(g);
      (inside == 1 ? single : multiple).push_back(t);
    }
    if (single.empty()) {  // the whole surface around here shrank to the point: drop it
      for (int t : multiple) is_removed[static_cast<std::size_t>(t)] = 1;
      result.removed_triangles += multiple.size();
      continue;
    }
    link.clear();
    for (int t : single) {
      const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
      for (int c = 0; c < 3; ++c) {
        if (group_of[static_cast<std::size_t>(tri[static_cast<std::size_t>(c)])] != static_cast<int>(g)) continue;
        link.push_back({tri[static_cast<std::size_t>((c + 1) % 3)], tri[static_cast<std::size_t>((c + 2) % 3)], t});
      }
    }
    if (!split_link(link, pieces)) {
      result.kept_degenerate_triangles += multiple.size();
      continue;
    }
    // One vertex per piece of the link: the group's vertices in ascending order, then new ones at the
    // same point. Several pieces (a pinch) cut the surface apart there instead of pinching it.
    const Vec3 point = mesh.points[static_cast<std::size_t>(coincident[group_start[g]].first)];
    for (std::size_t piece = 0; piece < pieces.size(); ++piece) {
      int survivor;
      if (group_start[g] + piece < group_start[g + 1]) {
        survivor = coincident[group_start[g] + piece].first;
      } else {
        survivor = static_cast<int>(mesh.points.size());
        mesh.points.push_back(point);
        group_of.push_back(-1);
      }
      for (int t : pieces[piece]) {
        auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        for (int c = 0; c < 3; ++c)
          if (group_of[static_cast<std::size_t>(tri[static_cast<std::size_t>(c)])] == static_cast<int>(g))
            tri[static_cast<std::size_t>(c)] = survivor;
      }
    }
    if (pieces.size() > 1) ++result.split_points;
    for (int t : multiple) is_removed[static_cast<std::size_t>(t)] = 1;
    result.removed_triangles += multiple.size();
  }

  // Compact: drop removed triangles and the vertices no triangle uses any more, keeping the order.
  std::vector<int> new_index(mesh.points.size(), -1);
  std::size_t kept_triangles = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (is_removed[t]) continue;
    for (int v : mesh.triangles[t]) new_index[static_cast<std::size_t>(v)] = 0;
    mesh.triangles[kept_triangles++] = mesh.triangles[t];
  }
  mesh.triangles.resize(kept_triangles);
  std::size_t kept_points = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (new_index[v] < 0) continue;
    new_index[v] = static_cast<int>(kept_points);
    mesh.points[kept_points++] = mesh.points[v];
  }
  result.merged_vertices = mesh.points.size() - kept_points;
  mesh.points.resize(kept_points);
  for (auto& tri : mesh.triangles)
    for (int& v : tri) v = new_index[static_cast<std::size_t>(v)];
  return result;
}

}  // namespace core
