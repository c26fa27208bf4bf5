#pragma once
//! \file Internal to vol2tet's mesher: voxel offsets and local positions in a label block (i fastest).

#include <array>
#include <cstddef>

#include "libcore/geometry/vec3.h"
#include "libcore/tetmesh/label_mesh_cgal.h"

namespace core::label_stages {

inline std::size_t offset_of(const std::array<int, 3>& size, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(size[0]) *
             (static_cast<std::size_t>(j) + static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(k));
}

//! Local millimetres of voxel offset `n` (voxel (i, j, k) at (i sx, j sy, k sz)).
inline Vec3 local_of(const detail::LabelBlock& b, std::size_t n) {
  const std::size_t sy = static_cast<std::size_t>(b.size[0]), sz = sy * static_cast<std::size_t>(b.size[1]);
  return Vec3{static_cast<double>(n % sy) * b.spacing[0],
              static_cast<double>((n / sy) % static_cast<std::size_t>(b.size[1])) * b.spacing[1],
              static_cast<double>(n / sz) * b.spacing[2]};
}

}  // namespace core::label_stages
