#include "libcore/volume/voxel_runs.h"

#include <algorithm>
#include <numeric>

namespace core {

namespace {

// A row of earlier runs to join: offset (dj, dk), and whether runs one voxel apart along i touch
// (a diagonal step along i is part of the neighbourhood).
struct RowLink {
  int dj, dk;
  bool is_widened;
};

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

// The root is always the earlier run: components end up numbered by their first run.
void join(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a == b) return;
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

RunComponents label(const VoxelRuns& runs, const std::vector<RowLink>& links) {
  std::vector<std::uint32_t> parent(runs.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (int k = 0; k < runs.nz; ++k)
    for (int j = 0; j < runs.ny; ++j) {
      const std::size_t row = static_cast<std::size_t>(j) + static_cast<std::size_t>(runs.ny) * static_cast<std::size_t>(k);
      const std::size_t begin = runs.row_begin[row], end = runs.row_begin[row + 1];
      if (begin == end) continue;
      for (const RowLink& link : links) {
        const int oj = j + link.dj, ok = k + link.dk;
        if (oj < 0 || oj >= runs.ny || ok < 0) continue;
        const std::size_t other = static_cast<std::size_t>(oj) + static_cast<std::size_t>(runs.ny) * static_cast<std::size_t>(ok);
        const int reach = link.is_widened ? 1 : 0;
        // Both rows are sorted along i: sweep them together.
        std::size_t a = begin, b = runs.row_begin[other];
        const std::size_t b_end = runs.row_begin[other + 1];
        while (a < end && b < b_end) {
          if (runs.first[a] <= runs.last[b] + reach && runs.first[b] <= runs.last[a] + reach)
            join(parent, static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
          // Move on from the run that ends first; it can meet no later run of the other row.
          if (runs.last[a] < runs.last[b]) {
            ++a;
          } else {
            ++b;
          }
        }
      }
    }
  RunComponents out;
  out.of_run.resize(runs.size());
  std::vector<std::uint32_t> id_of_root(runs.size(), UINT32_MAX);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::uint32_t root = find(parent, static_cast<std::uint32_t>(r));
    if (id_of_root[root] == UINT32_MAX) {  // roots come first in their component: ids in first-run order
      id_of_root[root] = static_cast<std::uint32_t>(out.sizes.size());
      out.sizes.push_back(0);
    }
    out.of_run[r] = id_of_root[root];
    out.sizes[id_of_root[root]] += runs.length(r);
  }
  return out;
}

}  // namespace

RunComponents run_components(const VoxelRuns& runs, Connectivity3D connectivity) {
  switch (connectivity) {
    case Connectivity3D::faces:
      return label(runs, {{-1, 0, false}, {0, -1, false}});
    case Connectivity3D::edges:
      return label(runs, {{-1, 0, true}, {0, -1, true}, {-1, -1, false}, {1, -1, false}});
    case Connectivity3D::corners:
      break;
  }
  return label(runs, {{-1, 0, true}, {0, -1, true}, {-1, -1, true}, {1, -1, true}});
}

RunComponents run_components_2d(const VoxelRuns& runs, bool is_square) {
  return label(runs, {{-1, 0, is_square}});
}

}  // namespace core
