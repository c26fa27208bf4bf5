#include "libcore/volume/distance_transform.h"

#include <algorithm>
#include <cstddef>

#include "libcore/errors.h"
#include "libcore/volume/for_each_item.h"

namespace core {

namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// out[u] = min_i (u - i)^2 + g[i] for one line of m values (Meijster's second phase, which is exact
// for any non-negative integers g, so "no target" can be a large number).
void envelope(const std::int64_t* g, std::int64_t* out, int m, std::vector<int>& s, std::vector<int>& t) {
  auto f = [g](std::int64_t x, int i) { return (x - i) * (x - i) + g[i]; };
  // The last x where i's parabola is at most u's (i < u).
  auto sep = [g](std::int64_t i, std::int64_t u) {
    return floor_div(u * u - i * i + g[u] - g[i], 2 * (u - i));
  };
  s.assign(static_cast<std::size_t>(m), 0);
  t.assign(static_cast<std::size_t>(m), 0);
  int q = 0;
  for (int u = 1; u < m; ++u) {
    while (q >= 0 && f(t[static_cast<std::size_t>(q)], s[static_cast<std::size_t>(q)]) > f(t[static_cast<std::size_t>(q)], u)) --q;
    if (q < 0) {
      q = 0;
      s[0] = u;
    } else {
      const std::int64_t w = 1 + sep(s[static_cast<std::size_t>(q)], u);
      if (w < m) {
        ++q;
        s[static_cast<std::size_t>(q)] = u;
        t[static_cast<std::size_t>(q)] = static_cast<int>(w);
      }
    }
  }
  for (int u = m - 1; u >= 0; --u) {
    out[u] = std::min<std::int64_t>(f(u, s[static_cast<std::size_t>(q)]), no_target);
    if (u == t[static_cast<std::size_t>(q)]) --q;
  }
}

}  // namespace

std::vector<std::int32_t> squared_distances(const std::vector<std::uint8_t>& is_target, const std::array<int, 3>& size,
                                            int threads) {
  const std::int64_t reach = std::int64_t(size[0]) * size[0] + std::int64_t(size[1]) * size[1] +
                             std::int64_t(size[2]) * size[2];
  if (reach >= no_target) throw ProcessingError("block too large for the distance transform");
  std::vector<std::int32_t> d(is_target.size());
  for (std::size_t n = 0; n < d.size(); ++n) d[n] = is_target[n] ? 0 : no_target;
  const std::array<std::size_t, 3> stride{1, static_cast<std::size_t>(size[0]),
                                          static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1])};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const int m = size[axis];
    const std::size_t a = (axis + 1) % 3, b = (axis + 2) % 3;  // the other two axes
    const std::size_t lines = static_cast<std::size_t>(size[a]) * static_cast<std::size_t>(size[b]);
    for_each_item(lines, threads, [&](std::size_t line) {
      const std::size_t ia = line % static_cast<std::size_t>(size[a]), ib = line / static_cast<std::size_t>(size[a]);
      const std::size_t base = ia * stride[a] + ib * stride[b];
      thread_local std::vector<std::int64_t> g, out;
      thread_local std::vector<int> s, t;
      g.resize(static_cast<std::size_t>(m));
      out.resize(static_cast<std::size_t>(m));
      for (int x = 0; x < m; ++x) g[static_cast<std::size_t>(x)] = d[base + static_cast<std::size_t>(x) * stride[axis]];
      envelope(g.data(), out.data(), m, s, t);
      for (int x = 0; x < m; ++x)
        d[base + static_cast<std::size_t>(x) * stride[axis]] = static_cast<std::int32_t>(out[static_cast<std::size_t>(x)]);
    });
  }
  return d;
}

}  // namespace core
