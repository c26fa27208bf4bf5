#pragma once
//! \file Label blocks built in code for the label-stage tests.

#include <array>
#include <cstddef>

#include "libcore/tetmesh/label_mesh_cgal.h"

// A block of `size` voxels of 1 mm, all background.
inline core::detail::LabelBlock empty_label_block(std::array<int, 3> size) {
  core::detail::LabelBlock b;
  b.size = size;
  b.spacing = {1, 1, 1};
  b.subdomain.assign(
      static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(size[2]), 0);
  return b;
}
