#pragma once
//! \file Internal to vol2tet's mesher: a per-voxel array held as runs of equal values while it is
//! not in use. Most of a label block is background and its labels come in long runs along rows:
//! the whole frog's component ids are 128 MB dense and about 1.5 MB as runs, and CGAL's triangulation
//! is at its largest while they wait for the coverage accounting.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace core::label_stages {

struct Runs {
  std::vector<std::int32_t> values;    //!< the value of each run, in order
  std::vector<std::uint32_t> lengths;  //!< its length, >= 1
  std::size_t size = 0;                //!< the dense array's length
};

//! The runs of `dense`: consecutive equal values become one run (split when longer than 2^32 - 1).
Runs encode_runs(const std::vector<std::int32_t>& dense);

//! The dense array again: decode_runs(encode_runs(x)) == x.
std::vector<std::int32_t> decode_runs(const Runs& runs);

}  // namespace core::label_stages
