#include "libcore/surface/topology.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "libcore/errors.h"

namespace core {
namespace {

// Prefix sums in place: counts[i] becomes the start of bucket i; returns the total.
std::size_t exclusive_scan(std::vector<std::size_t>& counts) {
  std::size_t total = 0;
  for (auto& c : counts) {
    const std::size_t n = c;
    c = total;
    total += n;
  }
  return total;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// Per face around v (in vertex_faces order), the position of its fan's representative: faces are
// joined through each edge (v, w) by a union-find over the few faces around v.
std::vector<int> fan_labels(const SurfaceTopology& topology, int v) {
  const IndexSpan faces = topology.vertex_faces(v);
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto local = [&faces](int f) {
    return static_cast<int>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
  };
  for (int w : topology.vertex_neighbours(v)) {
    const IndexSpan hs = topology.edge_half_edges(topology.find_edge(v, w));
    const int first = find_root(parent, local(hs[0] / 3));
    for (std::size_t k = 1; k < hs.size(); ++k) {
      const int other = find_root(parent, local(hs[k] / 3));
      if (other != first) parent[static_cast<std::size_t>(other)] = first;
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = find_root(parent, static_cast<int>(i));
  return parent;
}

// The loops of boundary_loops(), with the boundary half-edge each starts with.
std::vector<std::vector<int>> loops_and_starts(const SurfaceTopology& topology, std::vector<int>* starts);

}  // namespace

SurfaceTopology::SurfaceTopology(const SurfaceMesh& mesh) {
  const std::size_t n_vertices = mesh.points.size();
  const std::size_t n_faces = mesh.triangles.size();
  const std::size_t n_half = 3 * n_faces;
  triangles_.resize(n_half);
  for (std::size_t f = 0; f < n_faces; ++f)
    for (std::size_t i = 0; i < 3; ++i) {
      const int v = mesh.triangles[f][i];
      if (v < 0 || static_cast<std::size_t>(v) >= n_vertices)
        throw InputError("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " of " +
                         std::to_string(n_vertices));
      triangles_[3 * f + i] = v;
    }

  // Half-edges bucketed by their lower vertex, in ascending order within a bucket.
  std::vector<std::size_t> bucket(n_vertices + 1, 0);
  for (std::size_t h = 0; h < n_half; ++h) {
    const int a = from(static_cast<int>(h)), b = to(static_cast<int>(h));
    if (a != b) ++bucket[static_cast<std::size_t>(std::min(a, b))];
  }
  const std::size_t n_proper = exclusive_scan(bucket);
  bucket[n_vertices] = n_proper;
  std::vector<int> by_lo(n_proper);
  {
    std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t h = 0; h < n_half; ++h) {
      const int a = from(static_cast<int>(h)), b = to(static_cast<int>(h));
      if (a != b) by_lo[fill[static_cast<std::size_t>(std::min(a, b))]++] = static_cast<int>(h);
    }
  }

  // Within a bucket, a stable sort on the higher vertex groups the half-edges of one edge and keeps
  // them ascending. Buckets hold a vertex's degree worth of entries: insertion sort is fastest.
  half_edge_edge_.assign(n_half, -1);
  edges_.reserve(n_proper / 2 + 1);
  edge_offsets_.reserve(n_proper / 2 + 2);
  edge_half_edges_.reserve(n_proper);
  lo_edge_offsets_.assign(n_vertices + 1, 0);
  auto hi_of = [this](int h) { return std::max(from(h), to(h)); };
  for (std::size_t v = 0; v < n_vertices; ++v) {
    lo_edge_offsets_[v] = edges_.size();
    int* first = by_lo.data() + bucket[v];
    int* last = by_lo.data() + bucket[v + 1];
    for (int* i = first + 1; i < last; ++i) {
      const int h = *i;
      const int key = hi_of(h);
      int* j = i;
      while (j > first && hi_of(*(j - 1)) > key) {
        *j = *(j - 1);
        --j;
      }
      *j = h;
    }
    for (int* i = first; i < last;) {
      const int hi = hi_of(*i);
      const int e = static_cast<int>(edges_.size());
      edges_.push_back({static_cast<int>(v), hi});
      edge_offsets_.push_back(edge_half_edges_.size());
      for (; i < last && hi_of(*i) == hi; ++i) {
        edge_half_edges_.push_back(*i);
        half_edge_edge_[static_cast<std::size_t>(*i)] = e;
      }
    }
  }
  lo_edge_offsets_[n_vertices] = edges_.size();
  edge_offsets_.push_back(edge_half_edges_.size());

  // Faces per vertex, each once (a face with a repeated index lists its vertex once).
  vertex_face_offsets_.assign(n_vertices + 1, 0);
  auto is_first_occurrence = [this](std::size_t f, std::size_t i) {
    for (std::size_t k = 0; k < i; ++k)
      if (triangles_[3 * f + k] == triangles_[3 * f + i]) return false;
    return true;
  };
  for (std::size_t f = 0; f < n_faces; ++f)
    for (std::size_t i = 0; i < 3; ++i)
      if (is_first_occurrence(f, i)) ++vertex_face_offsets_[static_cast<std::size_t>(triangles_[3 * f + i])];
  vertex_face_offsets_[n_vertices] = exclusive_scan(vertex_face_offsets_);
  vertex_faces_.resize(vertex_face_offsets_[n_vertices]);
  {
    std::vector<std::size_t> fill(vertex_face_offsets_.begin(), vertex_face_offsets_.end() - 1);
    for (std::size_t f = 0; f < n_faces; ++f)
      for (std::size_t i = 0; i < 3; ++i)
        if (is_first_occurrence(f, i))
          vertex_faces_[fill[static_cast<std::size_t>(triangles_[3 * f + i])]++] = static_cast<int>(f);
  }

  // Neighbours from the sorted edges: appending in edge order leaves every list ascending (a vertex's
  // lower neighbours come from earlier edges than its higher ones).
  vertex_neighbour_offsets_.assign(n_vertices + 1, 0);
  for (const auto& e : edges_) {
    ++vertex_neighbour_offsets_[static_cast<std::size_t>(e[0])];
    ++vertex_neighbour_offsets_[static_cast<std::size_t>(e[1])];
  }
  vertex_neighbour_offsets_[n_vertices] = exclusive_scan(vertex_neighbour_offsets_);
  vertex_neighbours_.resize(vertex_neighbour_offsets_[n_vertices]);
  {
    std::vector<std::size_t> fill(vertex_neighbour_offsets_.begin(), vertex_neighbour_offsets_.end() - 1);
    for (const auto& e : edges_) {
      vertex_neighbours_[fill[static_cast<std::size_t>(e[0])]++] = e[1];
      vertex_neighbours_[fill[static_cast<std::size_t>(e[1])]++] = e[0];
    }
  }
}

bool SurfaceTopology::is_inconsistent_edge(int e) const {
  if (edge_valence(e) != 2) return false;
  const IndexSpan h = edge_half_edges(e);
  return from(h[0]) == from(h[1]);
}

int SurfaceTopology::find_edge(int a, int b) const {
  if (a == b) return -1;
  const int lo = std::min(a, b), hi = std::max(a, b);
  const auto first = edges_.begin() + static_cast<std::ptrdiff_t>(lo_edge_offsets_[static_cast<std::size_t>(lo)]);
  const auto last = edges_.begin() + static_cast<std::ptrdiff_t>(lo_edge_offsets_[static_cast<std::size_t>(lo) + 1]);
  const auto it = std::lower_bound(first, last, hi, [](const std::array<int, 2>& e, int value) { return e[1] < value; });
  return (it != last && (*it)[1] == hi) ? static_cast<int>(it - edges_.begin()) : -1;
}

bool SurfaceTopology::is_boundary_vertex(int v) const {
  for (int w : vertex_neighbours(v))
    if (is_boundary_edge(find_edge(v, w))) return true;
  return false;
}

int SurfaceTopology::fan_count(int v) const {
  int groups = 0;
  const std::vector<int> labels = fan_labels(*this, v);
  for (std::size_t i = 0; i < labels.size(); ++i) groups += labels[i] == static_cast<int>(i);
  return groups;
}

std::vector<std::vector<int>> boundary_loops(const SurfaceTopology& topology) {
  return loops_and_starts(topology, nullptr);
}

namespace {
std::vector<std::vector<int>> loops_and_starts(const SurfaceTopology& topology, std::vector<int>* starts) {
  // Boundary half-edges (ascending) and, per vertex, the ones that start or end there.
  const std::size_t n_vertices = topology.n_vertices();
  std::vector<int> boundary;
  for (std::size_t e = 0; e < topology.n_edges(); ++e)
    if (topology.is_boundary_edge(static_cast<int>(e))) boundary.push_back(topology.edge_half_edges(static_cast<int>(e))[0]);
  std::sort(boundary.begin(), boundary.end());
  std::vector<std::size_t> offsets(n_vertices + 1, 0);
  for (int h : boundary) {
    ++offsets[static_cast<std::size_t>(topology.from(h))];
    ++offsets[static_cast<std::size_t>(topology.to(h))];
  }
  offsets[n_vertices] = exclusive_scan(offsets);
  std::vector<int> incident(offsets[n_vertices]);  // indices into `boundary`
  {
    std::vector<std::size_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < boundary.size(); ++k) {
      incident[fill[static_cast<std::size_t>(topology.from(boundary[k]))]++] = static_cast<int>(k);
      incident[fill[static_cast<std::size_t>(topology.to(boundary[k]))]++] = static_cast<int>(k);
    }
  }
  std::vector<char> used(boundary.size(), 0);
  // The next unused boundary edge at v: one leaving v (the faces' direction) if any, else one
  // arriving (the orientation flips there, as on a Moebius strip). Returns the vertex it leads to.
  auto advance = [&](int v) -> int {
    const auto first = incident.begin() + static_cast<std::ptrdiff_t>(offsets[static_cast<std::size_t>(v)]);
    const auto last = incident.begin() + static_cast<std::ptrdiff_t>(offsets[static_cast<std::size_t>(v) + 1]);
    for (int pass = 0; pass < 2; ++pass)
      for (auto it = first; it != last; ++it) {
        const int h = boundary[static_cast<std::size_t>(*it)];
        if (used[static_cast<std::size_t>(*it)] || (pass == 0 && topology.from(h) != v)) continue;
        used[static_cast<std::size_t>(*it)] = 1;
        return topology.from(h) == v ? topology.to(h) : topology.from(h);
      }
    return -1;
  };

  std::vector<std::vector<int>> loops;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    if (used[k]) continue;
    used[k] = 1;
    const int start = boundary[k];
    const int v0 = topology.from(start);
    std::vector<int> loop{v0};
    // Every vertex has an even number of boundary edges on a manifold boundary, so the walk returns
    // to v0; on a non-manifold one it may stop early, and the chain is then the loop.
    for (int v = topology.to(start); v != v0 && v >= 0; v = advance(v)) loop.push_back(v);
    loops.push_back(std::move(loop));
    if (starts) starts->push_back(start);
  }
  return loops;
}
}  // namespace

Shells face_shells(const SurfaceTopology& topology) {
  const std::size_t n_faces = topology.n_faces();
  std::vector<int> parent(n_faces);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t e = 0; e < topology.n_edges(); ++e) {
    const IndexSpan hs = topology.edge_half_edges(static_cast<int>(e));
    int root = find_root(parent, hs[0] / 3);
    for (std::size_t k = 1; k < hs.size(); ++k) {
      const int other = find_root(parent, hs[k] / 3);
      // Union by lower index keeps the root of a component its lowest face.
      if (other < root) {
        parent[static_cast<std::size_t>(root)] = other;
        root = other;
      } else if (other > root) {
        parent[static_cast<std::size_t>(other)] = root;
      }
    }
  }
  Shells shells;
  shells.shell_of_face.assign(n_faces, -1);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const int root = find_root(parent, static_cast<int>(f));
    if (root == static_cast<int>(f)) shells.shell_of_face[f] = shells.count++;
    shells.shell_of_face[f] = shells.shell_of_face[static_cast<std::size_t>(root)];
  }
  return shells;
}

std::vector<ShellTopology> shell_topology(const SurfaceTopology& topology, const Shells& shells) {
  std::vector<ShellTopology> result(static_cast<std::size_t>(shells.count));
  const std::size_t n_faces = topology.n_faces();
  for (std::size_t f = 0; f < n_faces; ++f) {
    ShellTopology& s = result[static_cast<std::size_t>(shells.shell_of_face[f])];
    if (s.first_face < 0) s.first_face = static_cast<int>(f);
    ++s.faces;
  }
  for (std::size_t e = 0; e < topology.n_edges(); ++e) {
    const int shell = shells.shell_of_face[static_cast<std::size_t>(topology.edge_half_edges(static_cast<int>(e))[0] / 3)];
    ShellTopology& s = result[static_cast<std::size_t>(shell)];
    ++s.edges;
    if (topology.is_boundary_edge(static_cast<int>(e))) ++s.boundary_edges;
    if (topology.is_non_manifold_edge(static_cast<int>(e))) ++s.non_manifold_edges;
  }
  // A vertex counts once in every shell its faces touch.
  std::vector<int> seen_shells;
  for (std::size_t v = 0; v < topology.n_vertices(); ++v) {
    const IndexSpan faces = topology.vertex_faces(static_cast<int>(v));
    if (faces.empty()) continue;
    seen_shells.clear();
    for (int f : faces) seen_shells.push_back(shells.shell_of_face[static_cast<std::size_t>(f)]);
    std::sort(seen_shells.begin(), seen_shells.end());
    seen_shells.erase(std::unique(seen_shells.begin(), seen_shells.end()), seen_shells.end());
    for (int s : seen_shells) ++result[static_cast<std::size_t>(s)].vertices;
    // Fans never span shells (they are edge-connected), so a vertex is non-manifold in a shell when
    // that shell has more than one of its fans. Only counted when there are more fans than shells.
    const std::vector<int> labels = fan_labels(topology, static_cast<int>(v));
    std::size_t fans = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) fans += labels[i] == static_cast<int>(i);
    if (fans > seen_shells.size()) {
      std::vector<int> fans_per_shell(seen_shells.size(), 0);
      for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels[i] == static_cast<int>(i)) {
          const int s = shells.shell_of_face[static_cast<std::size_t>(faces[i])];
          ++fans_per_shell[static_cast<std::size_t>(
              std::lower_bound(seen_shells.begin(), seen_shells.end(), s) - seen_shells.begin())];
        }
      for (std::size_t i = 0; i < seen_shells.size(); ++i)
        if (fans_per_shell[i] > 1) ++result[static_cast<std::size_t>(seen_shells[i])].non_manifold_vertices;
    }
  }

  // Orientability: propagate an orientation sign across manifold edges, per shell, breadth first.
  // Crossing an edge that both faces traverse the same way flips the neighbour's sign; a conflict
  // means no consistent orientation exists.
  std::vector<signed char> sign(n_faces, 0);
  std::vector<int> queue;
  for (std::size_t seed = 0; seed < n_faces; ++seed) {
    if (sign[seed] != 0) continue;
    ShellTopology& s = result[static_cast<std::size_t>(shells.shell_of_face[seed])];
    sign[seed] = 1;
    queue.assign(1, static_cast<int>(seed));
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int f = queue[q];
      for (int i = 0; i < 3; ++i) {
        const int h = 3 * f + i;
        const int e = topology.edge_of(h);
        if (e < 0 || topology.edge_valence(e) != 2) continue;
        const IndexSpan hs = topology.edge_half_edges(e);
        const int g_half = hs[0] == h ? hs[1] : hs[0];
        const int g = g_half / 3;
        if (g == f) {  // a face using one edge twice cannot be oriented against itself
          s.is_orientable = false;
          continue;
        }
        const bool is_same_direction = topology.from(g_half) == topology.from(h);
        const signed char wanted = static_cast<signed char>(is_same_direction ? -sign[static_cast<std::size_t>(f)]
                                                                             : sign[static_cast<std::size_t>(f)]);
        if (sign[static_cast<std::size_t>(g)] == 0) {
          sign[static_cast<std::size_t>(g)] = wanted;
          queue.push_back(g);
        } else if (sign[static_cast<std::size_t>(g)] != wanted) {
          s.is_orientable = false;
        }
      }
    }
  }

  std::vector<int> starts;
  loops_and_starts(topology, &starts);
  for (int h : starts) ++result[static_cast<std::size_t>(shells.shell_of_face[static_cast<std::size_t>(h / 3)])].boundary_loops;

  for (auto& s : result) {
    s.euler_characteristic = static_cast<long>(s.vertices) - static_cast<long>(s.edges) + static_cast<long>(s.faces);
    const long twice_genus = 2 - static_cast<long>(s.boundary_loops) - s.euler_characteristic;
    if (s.is_manifold() && s.is_orientable && twice_genus >= 0 && twice_genus % 2 == 0)
      s.genus = static_cast<int>(twice_genus / 2);
  }
  return result;
}

long euler_characteristic(const SurfaceTopology& topology) {
  long used = 0;
  for (std::size_t v = 0; v < topology.n_vertices(); ++v) used += !topology.is_isolated_vertex(static_cast<int>(v));
  return used - static_cast<long>(topology.n_edges()) + static_cast<long>(topology.n_faces());
}

}  // namespace core
