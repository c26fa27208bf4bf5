#pragma once
//! \file A tetrahedral mesh in millimetres, as TetGen's .node/.ele/.face or VTK files hold it.

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

//! A named array of values per point (a VTK file's point data, e.g. an FE displacement).
struct PointField {
  std::string name;
  int components = 1;          //!< 1 for a scalar, 3 for a vector, ...
  std::vector<double> values;  //!< n_points x components, row-major
};

struct TetMesh {
  std::vector<Vec3> points;
  int n_point_attributes = 0;
  std::vector<double> point_attributes;  //!< n_points x n_point_attributes, row-major
  std::vector<int> point_marker;         //!< per-point boundary marker, empty when absent
  std::vector<PointField> point_fields;  //!< named point data (VTK inputs), empty when absent

  //! 0-based point indices; positive volume when p3 sees (p0, p1, p2) counter-clockwise (VTK_TETRA).
  std::vector<std::array<int, 4>> tets;
  int n_tet_attributes = 0;
  std::vector<double> tet_attributes;  //!< n_tets x n_tet_attributes; attribute 0 is the region

  //! Quadratic (10-node) tets: per tet, the point on each edge, in VTK_QUADRATIC_TETRA's (and Abaqus
  //! C3D10's) order of edges 01, 12, 02, 03, 13, 23. Empty for a linear mesh.
  std::vector<std::array<int, 6>> midside;

  //! Boundary (or constrained) triangles, 0-based, with TetGen boundary markers.
  std::vector<std::array<int, 3>> faces;
  std::vector<int> face_marker;  //!< per-face marker, empty when absent

  //! Names of regions by label (e.g. a segmentation's segment names), as far as they are known.
  std::map<int, std::string> region_names;

  std::size_t n_points() const { return points.size(); }
  std::size_t n_tets() const { return tets.size(); }
  bool is_quadratic() const { return !midside.empty(); }
  bool has_region() const { return n_tet_attributes > 0; }
  //! Region attribute of tet `t`. \pre has_region()
  double region(std::size_t t) const { return tet_attributes[t * n_tet_attributes]; }
};

}  // namespace core
