#pragma once
//! \file A triangle surface in millimetres, as the .ply files between tools hold it.

#include <array>
#include <cstddef>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

struct SurfaceMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;  //!< 0-based point indices, outward orientation
  std::vector<int> region;   //!< per-triangle region label, empty when absent
  std::vector<int> region2;  //!< per-triangle label on the other side of an interface, empty when absent
  std::vector<double> quality;  //!< per-vertex scalar (PLY vertex property `quality`), empty when absent

  std::size_t n_vertices() const { return points.size(); }
  std::size_t n_triangles() const { return triangles.size(); }
  bool has_region() const { return !region.empty(); }
  bool has_region2() const { return !region2.empty(); }
};

}  // namespace core
