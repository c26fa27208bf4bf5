#pragma once
//! \file Internal to vol2tet's mesher: the points CGAL's first rays start from.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_stages/components.h"

namespace core::label_stages {

struct Seeds {
  std::vector<detail::CgalSeed> points;
  std::size_t cavities = 0;
  std::size_t component_seeds = 0;  //!< the first ones: components and cavities; then thin parts
};

//! The deepest voxel of every component kept and of every cavity, and one thin voxel per 3x3x3 cell
//! of thin parts.
Seeds make_seeds(const detail::LabelBlock& b, const Components& c, const std::vector<bool>& is_dropped,
                 const std::vector<std::uint8_t>& is_thin, int threads);

}  // namespace core::label_stages
