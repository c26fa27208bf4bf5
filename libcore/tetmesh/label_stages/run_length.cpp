// Per-voxel arrays as runs of equal values.

#include "libcore/tetmesh/label_stages/run_length.h"

#include <algorithm>
#include <limits>

namespace core::label_stages {

Runs encode_runs(const std::vector<std::int32_t>& dense) {
  Runs runs;
  runs.size = dense.size();
  constexpr std::uint32_t longest = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t n = 0; n < dense.size();) {
    std::size_t end = n + 1;
    while (end < dense.size() && dense[end] == dense[n] && end - n < longest) ++end;
    runs.values.push_back(dense[n]);
    runs.lengths.push_back(static_cast<std::uint32_t>(end - n));
    n = end;
  }
  return runs;
}

std::vector<std::int32_t> decode_runs(const Runs& runs) {
  std::vector<std::int32_t> dense;
  dense.reserve(runs.size);
  for (std::size_t r = 0; r < runs.values.size(); ++r) dense.insert(dense.end(), runs.lengths[r], runs.values[r]);
  return dense;
}

}  // namespace core::label_stages
