// Connected components of the labels and of the background, and the small ones dropped.

#include "libcore/tetmesh/label_stages/components.h"

namespace core::label_stages {

using detail::LabelBlock;

Components find_components(const LabelBlock& b, bool of_background) {
  Components c;
  c.id.assign(b.subdomain.size(), -1);
  std::vector<std::size_t> stack;
  const std::size_t nx = static_cast<std::size_t>(b.size[0]), ny = static_cast<std::size_t>(b.size[1]),
                    nz = static_cast<std::size_t>(b.size[2]);
  const std::size_t sy = nx, sz = nx * ny;
  for (std::size_t start = 0; start < b.subdomain.size(); ++start) {
    if ((b.subdomain[start] == 0) != of_background || c.id[start] >= 0) continue;
    const auto component = static_cast<std::int32_t>(c.voxels.size());
    const std::uint8_t value = b.subdomain[start];
    c.subdomain.push_back(value);
    c.voxels.push_back(0);
    c.index_sum.push_back({0, 0, 0});
    c.id[start] = component;
    stack.assign(1, start);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      ++c.voxels.back();
      const std::size_t i = n % sy, j = (n / sy) % ny, k = n / sz;
      auto& sum = c.index_sum.back();
      sum[0] += static_cast<double>(i), sum[1] += static_cast<double>(j), sum[2] += static_cast<double>(k);
      // Labelled voxels are off the block's faces (the margin), the background reaches them.
      auto visit = [&](std::size_t m) {
        if (b.subdomain[m] == value && c.id[m] < 0) c.id[m] = component, stack.push_back(m);
      };
      if (i > 0) visit(n - 1);
      if (i + 1 < nx) visit(n + 1);
      if (j > 0) visit(n - sy);
      if (j + 1 < ny) visit(n + sy);
      if (k > 0) visit(n - sz);
      if (k + 1 < nz) visit(n + sz);
    }
  }
  c.deepest.assign(c.voxels.size(), 0);
  c.depth.assign(c.voxels.size(), -1);
  return c;
}

std::vector<bool> drop_small_components(LabelBlock& b, const Components& c, std::size_t min_component) {
  std::vector<bool> is_dropped(c.voxels.size(), false);
  for (std::size_t n = 0; n < c.voxels.size(); ++n) is_dropped[n] = c.voxels[n] < min_component;
  for (std::size_t n = 0; n < b.subdomain.size(); ++n)
    if (c.id[n] >= 0 && is_dropped[static_cast<std::size_t>(c.id[n])]) b.subdomain[n] = 0;
  return is_dropped;
}

}  // namespace core::label_stages
