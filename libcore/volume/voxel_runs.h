#pragma once
//! \file Connected components of a dense block's voxels through runs: maximal stretches along i of
//! voxels a predicate accepts, joined with the overlapping runs of earlier rows by union-find. Work
//! and memory follow the number of runs, not of voxels, which is what makes components, cavities and
//! 2-D islands of large masks and backgrounds cheap.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/volume/neighbourhood.h"

namespace core {

//! The runs of a block of nx x ny x nz voxels (i fastest), row by row: row r = j + ny k.
struct VoxelRuns {
  int nx = 0, ny = 0, nz = 0;
  std::vector<int> first, last;            //!< i of each run's ends, both included
  std::vector<std::size_t> row_begin;      //!< runs of row r: [row_begin[r], row_begin[r + 1])

  std::size_t size() const { return first.size(); }
  std::size_t length(std::size_t run) const { return static_cast<std::size_t>(last[run] - first[run] + 1); }
};

//! Appends the runs of `nz` more slices of nx x ny values (i fastest) where is_member(value) holds, so
//! that a block read slab by slab gives the runs of the whole block. \pre runs.nx == nx, runs.ny == ny
template <class T, class Member>
void append_runs(const T* values, int nz, Member&& is_member, VoxelRuns& runs) {
  const int nx = runs.nx;
  const std::size_t rows = static_cast<std::size_t>(runs.ny) * static_cast<std::size_t>(nz);
  if (!runs.row_begin.empty()) runs.row_begin.pop_back();  // the end marker goes after the new rows
  for (std::size_t r = 0; r < rows; ++r) {
    runs.row_begin.push_back(runs.first.size());
    const T* row = values + r * static_cast<std::size_t>(nx);
    for (int i = 0; i < nx;) {
      if (!is_member(row[i])) {
        ++i;
        continue;
      }
      const int start = i;
      while (i < nx && is_member(row[i])) ++i;
      runs.first.push_back(start);
      runs.last.push_back(i - 1);
    }
  }
  runs.row_begin.push_back(runs.first.size());
  runs.nz += nz;
}

//! The runs of a block of nx x ny x nz values.
template <class T, class Member>
VoxelRuns collect_runs(const T* values, int nx, int ny, int nz, Member&& is_member) {
  VoxelRuns runs;
  runs.nx = nx;
  runs.ny = ny;
  append_runs(values, nz, is_member, runs);
  return runs;
}

//! Components of the runs: a component id per run, numbered in the order of each component's first
//! run (so component 0 holds the block's first member voxel in i-fastest order), and voxels per
//! component.
struct RunComponents {
  std::vector<std::uint32_t> of_run;
  std::vector<std::size_t> sizes;
};

//! \brief Components under 3-D `connectivity` (the block's rows in j and k).
RunComponents run_components(const VoxelRuns& runs, Connectivity3D connectivity);
//! \brief Components within each slice (k) separately, 4-connected or, with `is_square`, 8-connected.
RunComponents run_components_2d(const VoxelRuns& runs, bool is_square);

}  // namespace core
