// Cavities from runs of background voxels: a label block is mostly outside, and its background's
// components (a flood fill of every background voxel) and its distance to the labels (a transform of
// the whole block) took most of the preparation of the whole frog.

#include "libcore/tetmesh/label_stages/cavities.h"

#include <algorithm>
#include <array>
#include <limits>

#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/volume/distance_transform.h"

namespace core::label_stages {

using detail::LabelBlock;

namespace {

// Background runs [begin, end) of each row (j, k), rows in block order: row r's runs are
// runs[first[r]] .. runs[first[r + 1] - 1].
struct Runs {
  std::vector<std::array<int, 2>> runs;
  std::vector<std::size_t> first;
};

Runs background_runs(const LabelBlock& b) {
  Runs r;
  const int nx = b.size[0];
  const std::size_t rows = static_cast<std::size_t>(b.size[1]) * static_cast<std::size_t>(b.size[2]);
  r.first.reserve(rows + 1);
  for (std::size_t row = 0; row < rows; ++row) {
    r.first.push_back(r.runs.size());
    const std::uint8_t* v = b.subdomain.data() + row * static_cast<std::size_t>(nx);
    for (int i = 0; i < nx;) {
      if (v[i] != 0) {
        ++i;
        continue;
      }
      int end = i + 1;
      while (end < nx && v[end] == 0) ++end;
      r.runs.push_back({i, end});
      i = end;
    }
  }
  r.first.push_back(r.runs.size());
  return r;
}

// Union-find over runs; the smaller index becomes the root, so a set's root is its first run.
struct Sets {
  std::vector<std::size_t> parent;
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Joins the runs of rows `r` and `s` that share an i (6-neighbours across the rows).
void join_rows(const Runs& r, std::size_t row, std::size_t other, Sets& sets) {
  std::size_t a = r.first[row], b = r.first[other];
  const std::size_t a_end = r.first[row + 1], b_end = r.first[other + 1];
  while (a < a_end && b < b_end) {
    if (r.runs[a][0] < r.runs[b][1] && r.runs[b][0] < r.runs[a][1]) sets.join(a, b);
    if (r.runs[a][1] < r.runs[b][1])
      ++a;
    else
      ++b;
  }
}

}  // namespace

Cavities find_cavities(const LabelBlock& b, int threads) {
  Cavities out;
  const Runs r = background_runs(b);
  if (r.runs.empty()) return out;
  const std::size_t ny = static_cast<std::size_t>(b.size[1]), nz = static_cast<std::size_t>(b.size[2]);
  Sets sets;
  sets.parent.resize(r.runs.size());
  for (std::size_t n = 0; n < r.runs.size(); ++n) sets.parent[n] = n;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t row = j + ny * k;
      if (j + 1 < ny) join_rows(r, row, row + 1, sets);
      if (k + 1 < nz) join_rows(r, row, row + ny, sets);
    }
  // Runs in block order: a set is numbered at its first run, as a flood fill in block order
  // numbers its components. Set 0 (voxel 0's) is the outside.
  std::vector<std::int32_t> cavity_of_root(r.runs.size(), -1);
  std::vector<std::vector<std::size_t>> runs_of;  // per cavity, its runs in block order
  std::vector<std::array<int, 6>> box_of;         // per cavity, its box: lowest i, j, k, highest i, j, k
  for (std::size_t row = 0; row + 1 < r.first.size(); ++row)
    for (std::size_t n = r.first[row]; n < r.first[row + 1]; ++n) {
      const std::size_t root = sets.find(n);
      if (root == 0) continue;
      if (cavity_of_root[root] < 0) {
        cavity_of_root[root] = static_cast<std::int32_t>(runs_of.size());
        runs_of.emplace_back();
        box_of.push_back({b.size[0], b.size[1], b.size[2], -1, -1, -1});
      }
      const auto id = static_cast<std::size_t>(cavity_of_root[root]);
      runs_of[id].push_back(n);
      const int j = static_cast<int>(row % ny), k = static_cast<int>(row / ny);
      std::array<int, 6>& box = box_of[id];
      box = {std::min(box[0], r.runs[n][0]),     std::min(box[1], j), std::min(box[2], k),
             std::max(box[3], r.runs[n][1] - 1), std::max(box[4], j), std::max(box[5], k)};
    }
  out.deepest.assign(runs_of.size(), 0);
  out.depth.assign(runs_of.size(), -1);
  for (std::size_t id = 0; id < runs_of.size(); ++id) {
    // A cavity's nearest label voxel lies within one voxel of its box: from any of its voxels, a
    // walk along each axis meets a label before it leaves that box (the voxel beyond would be of
    // the cavity), so the distance to the labels is at most the distance to each face of the box.
    // A transform of that box gives the distances of a transform of the whole block.
    std::array<int, 3> lo, size;
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::max(0, box_of[id][a] - 1);
      size[a] = std::min(b.size[a] - 1, box_of[id][a + 3] + 1) - lo[a] + 1;
    }
    std::vector<std::uint8_t> is_label(static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) *
                                       static_cast<std::size_t>(size[2]));
    for (int k = 0; k < size[2]; ++k)
      for (int j = 0; j < size[1]; ++j)
        for (int i = 0; i < size[0]; ++i)
          is_label[offset_of(size, i, j, k)] = b.subdomain[offset_of(b.size, i + lo[0], j + lo[1], k + lo[2])] != 0;
    const std::vector<std::int32_t> to_label = squared_distances(is_label, size, threads);
    for (const std::size_t n : runs_of[id]) {
      const std::size_t row =
          static_cast<std::size_t>(std::upper_bound(r.first.begin(), r.first.end(), n) - r.first.begin()) - 1;
      const int j = static_cast<int>(row % ny), k = static_cast<int>(row / ny);
      for (int i = r.runs[n][0]; i < r.runs[n][1]; ++i) {
        const std::int32_t d = to_label[offset_of(size, i - lo[0], j - lo[1], k - lo[2])];
        if (d > out.depth[id]) out.depth[id] = d, out.deepest[id] = offset_of(b.size, i, j, k);
      }
    }
  }
  return out;
}

}  // namespace core::label_stages
