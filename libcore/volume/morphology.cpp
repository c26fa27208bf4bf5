#include "libcore/volume/morphology.h"

#include <cstdint>
#include <string>
#include <vector>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "libcore/volume/distance_transform.h"
#include "libcore/volume/for_each_item.h"
#include "libcore/volume/select.h"

namespace core {

namespace {

using Bits = std::vector<std::uint8_t>;

// Along one axis of the block: out = 1 where the window [x - r, x + r] holds any (is_all false) or only
// (is_all true) ones; the outside of the block counts as zeros.
void window_pass(Bits& bits, const std::array<int, 3>& size, std::size_t axis, int r, bool is_all, int threads) {
  const std::array<std::size_t, 3> stride{1, static_cast<std::size_t>(size[0]),
                                          static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1])};
  const std::size_t a = (axis + 1) % 3, b = (axis + 2) % 3;
  const int m = size[axis];
  const std::size_t lines = static_cast<std::size_t>(size[a]) * static_cast<std::size_t>(size[b]);
  for_each_item(lines, threads, [&](std::size_t line) {
    const std::size_t base = (line % static_cast<std::size_t>(size[a])) * stride[a] +
                             (line / static_cast<std::size_t>(size[a])) * stride[b];
    thread_local std::vector<int> ones;  // ones[x] = count of ones before x
    ones.assign(static_cast<std::size_t>(m) + 1, 0);
    for (int x = 0; x < m; ++x)
      ones[static_cast<std::size_t>(x) + 1] = ones[static_cast<std::size_t>(x)] + bits[base + static_cast<std::size_t>(x) * stride[axis]];
    for (int x = 0; x < m; ++x) {
      const int lo = x - r, hi = x + r;
      const int count = ones[static_cast<std::size_t>(std::min(hi, m - 1)) + 1] - ones[static_cast<std::size_t>(std::max(lo, 0))];
      const bool on = is_all ? (lo >= 0 && hi < m && count == 2 * r + 1) : count > 0;
      bits[base + static_cast<std::size_t>(x) * stride[axis]] = on ? 1 : 0;
    }
  });
}

void dilate_bits(Bits& bits, const std::array<int, 3>& size, const Morphology& p) {
  if (p.element == StructuringElement::cube) {
    for (std::size_t axis = 0; axis < 3; ++axis) window_pass(bits, size, axis, p.radius, false, p.threads);
    return;
  }
  const auto d = squared_distances(bits, size, p.threads);
  const std::int32_t r2 = p.radius * p.radius;
  for (std::size_t n = 0; n < bits.size(); ++n) bits[n] = d[n] <= r2 ? 1 : 0;
}

void erode_bits(Bits& bits, const std::array<int, 3>& size, const Morphology& p) {
  if (p.element == StructuringElement::cube) {
    for (std::size_t axis = 0; axis < 3; ++axis) window_pass(bits, size, axis, p.radius, true, p.threads);
    return;
  }
  Bits outside(bits.size());
  for (std::size_t n = 0; n < bits.size(); ++n) outside[n] = bits[n] ? 0 : 1;
  const auto d = squared_distances(outside, size, p.threads);
  const std::int32_t r2 = p.radius * p.radius;
  for (std::size_t n = 0; n < bits.size(); ++n) bits[n] = d[n] > r2 ? 1 : 0;
}

enum class Operation { dilate, erode, close, open };

MorphologyResult apply(Volume& volume, const Morphology& p, Operation operation, const char* option) {
  if (!is_mask(volume))
    throw UsageError(std::string(option) + " needs a mask (255 inside, 0 outside): select voxels with --label or " +
                     "--threshold before it");
  if (p.radius < 1) throw UsageError(std::string(option) + " radius must be at least 1, got " + std::to_string(p.radius));
  const IndexBox stored = stored_bounds(volume);
  if (stored.is_empty()) return {};
  // Room for a dilation (radius) plus a layer of background, which the erosion needs as its outside.
  DenseBlock<float> block = read_image_block(volume, stored.grown(p.radius + 1));
  const std::array<int, 3> size{block.box.size(0), block.box.size(1), block.box.size(2)};
  Bits bits(block.values.size());
  for (std::size_t n = 0; n < bits.size(); ++n) bits[n] = block.values[n] != 0.0f ? 1 : 0;
  if (operation == Operation::dilate || operation == Operation::close) dilate_bits(bits, size, p);
  if (operation != Operation::dilate) erode_bits(bits, size, p);
  if (operation == Operation::open) dilate_bits(bits, size, p);

  MorphologyResult result;
  const IndexBox inside = block.box.clipped(volume.geometry());
  for (int k = inside.first[2]; k <= inside.last[2]; ++k)
    for (int j = inside.first[1]; j <= inside.last[1]; ++j)
      for (int i = inside.first[0]; i <= inside.last[0]; ++i) {
        const std::size_t n = block.at(i, j, k);
        const bool was = block.values[n] != 0.0f;
        if (was && !bits[n]) ++result.removed;
        if (!was && bits[n]) ++result.added;
      }
  if (result.added + result.removed == 0) return result;
  for (std::size_t n = 0; n < bits.size(); ++n) block.values[n] = bits[n] ? mask_inside : 0.0f;
  volume = image_from_block(block, volume.geometry(), volume.metadata());
  return result;
}

}  // namespace

MorphologyResult dilate_mask(Volume& volume, const Morphology& params) {
  return apply(volume, params, Operation::dilate, "dilation");
}
MorphologyResult erode_mask(Volume& volume, const Morphology& params) {
  return apply(volume, params, Operation::erode, "erosion");
}
MorphologyResult close_mask(Volume& volume, const Morphology& params) {
  return apply(volume, params, Operation::close, "--close");
}
MorphologyResult open_mask(Volume& volume, const Morphology& params) {
  return apply(volume, params, Operation::open, "--open");
}

}  // namespace core
