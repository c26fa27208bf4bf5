#pragma once
//! \file Morton codes: cells of a 3-D grid numbered along a Z-order curve, so that cells near each
//!   other in space are mostly near each other in the order (the meshes' memory layouts sort by it).

#include <cstdint>

namespace core {

//! \brief The low 21 bits of x, y and z interleaved (x in bit 0, y in bit 1, z in bit 2, ...).
inline std::uint64_t morton_code(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  auto spread = [](std::uint64_t v) {  // the 21 low bits of v to every third bit
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

}  // namespace core
