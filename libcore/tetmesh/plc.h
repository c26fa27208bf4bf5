#pragma once
//! \file A piecewise linear complex: TetGen's .poly/.smesh input (points, polygonal facets with holes,
//! hole points and region seeds).

#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

struct PlcFacet {
  std::vector<std::vector<int>> polygons;  //!< 0-based point indices, one list per polygon
  std::vector<Vec3> holes;                 //!< a point inside each hole of the facet
  int marker = 0;                          //!< boundary marker
};

struct PlcRegion {
  Vec3 seed;                 //!< a point inside the region
  double attribute = 0;      //!< region attribute given to the tets
  double max_volume = -1;    //!< volume constraint in mm^3, -1 when none
};

struct Plc {
  std::vector<Vec3> points;
  int n_point_attributes = 0;
  std::vector<double> point_attributes;  //!< n_points x n_point_attributes
  std::vector<int> point_marker;         //!< empty when absent
  std::vector<PlcFacet> facets;
  bool has_facet_markers = false;
  std::vector<Vec3> holes;  //!< a point inside each volume hole
  std::vector<PlcRegion> regions;
};

}  // namespace core
