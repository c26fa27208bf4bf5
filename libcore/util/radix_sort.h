#pragma once
//! \file LSD radix sort of 64-bit keys: the sort behind face and edge matching of large meshes,
//! several times faster than std::sort at millions of keys.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace core {

//! Sorts `keys` ascending. `key_bits` (<= 64) bounds the significant bits, so fewer passes run.
inline void radix_sort(std::vector<std::uint64_t>& keys, int key_bits = 64) {
  constexpr int digit_bits = 16;
  constexpr std::size_t buckets = std::size_t(1) << digit_bits;
  std::vector<std::uint64_t> buffer(keys.size());
  std::vector<std::size_t> offsets(buckets);
  for (int shift = 0; shift < key_bits; shift += digit_bits) {
    std::fill(offsets.begin(), offsets.end(), 0);
    for (std::uint64_t k : keys) ++offsets[(k >> shift) & (buckets - 1)];
    std::size_t total = 0;
    for (auto& o : offsets) {
      const std::size_t count = o;
      o = total;
      total += count;
    }
    for (std::uint64_t k : keys) buffer[offsets[(k >> shift) & (buckets - 1)]++] = k;
    keys.swap(buffer);
  }
}

}  // namespace core
