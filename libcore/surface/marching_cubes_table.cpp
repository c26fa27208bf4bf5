#include "libcore/surface/marching_cubes_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core::mc {

namespace {

std::array<int, 3> corner_xyz(int corner) { return {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1}; }

Vec3 corner_point(int corner) {
  const auto c = corner_xyz(corner);
  return {double(c[0]), double(c[1]), double(c[2])};
}

// The axes other than `axis`, ascending.
std::array<int, 2> other_axes(int axis) {
  return axis == 0 ? std::array<int, 2>{1, 2} : axis == 1 ? std::array<int, 2>{0, 2} : std::array<int, 2>{0, 1};
}

// Whether edge e lies on the face {coordinate `axis` == side}.
bool is_edge_on_face(int edge, int axis, int side) {
  const int edge_axis = edge / 4;
  if (edge_axis == axis) return false;
  return corner_xyz(edge_corners(edge)[0])[static_cast<std::size_t>(axis)] == side;
}

bool share_face(int a, int b) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      if (is_edge_on_face(a, axis, side) && is_edge_on_face(b, axis, side)) return true;
  return false;
}

Vec3 edge_middle(int edge) {
  const auto c = edge_corners(edge);
  return 0.5 * (corner_point(c[0]) + corner_point(c[1]));
}

struct Segment {
  int from, to;  // cube edges
};

// The oriented contour segments on the six faces of `pattern`. A segment runs along m x n, where n
// is the face's outward normal and m points, within the face, from the inside corners to the outside
// ones: the inside part of the cube is bounded by the surface and by the inside part of the cube's
// faces, which induce opposite orientations on the curve between them, so the surface (normal from
// inside to outside, right-hand rule) traverses it against the face's counter-clockwise sense.
std::vector<Segment> face_segments(int pattern) {
  auto is_inside = [pattern](int corner) { return ((pattern >> corner) & 1) != 0; };
  std::vector<Segment> segments;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Vec3 normal = axis == 0 ? Vec3{1, 0, 0} : axis == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
      if (side == 0) normal = -1.0 * normal;
      std::vector<int> corners, crossings;
      for (int c = 0; c < 8; ++c)
        if (corner_xyz(c)[static_cast<std::size_t>(axis)] == side) corners.push_back(c);
      for (int e = 0; e < 12; ++e) {
        if (!is_edge_on_face(e, axis, side)) continue;
        const auto ends = edge_corners(e);
        if (is_inside(ends[0]) != is_inside(ends[1])) crossings.push_back(e);
      }
      std::vector<std::pair<Segment, Vec3>> pieces;  // segment and m
      if (crossings.size() == 2) {
        Vec3 in{}, out{};
        int n_in = 0, n_out = 0;
        for (int c : corners) {
          if (is_inside(c)) {
            in = in + corner_point(c);
            ++n_in;
          } else {
            out = out + corner_point(c);
            ++n_out;
          }
        }
        pieces.push_back({{crossings[0], crossings[1]}, (1.0 / n_out) * out - (1.0 / n_in) * in});
      } else if (crossings.size() == 4) {
        // Ambiguous face: cut off each inside corner, keeping them separated.
        Vec3 centre{};
        for (int c : corners) centre = centre + 0.25 * corner_point(c);
        for (int c : corners) {
          if (!is_inside(c)) continue;
          std::vector<int> around;
          for (int e : crossings) {
            const auto ends = edge_corners(e);
            if (ends[0] == c || ends[1] == c) around.push_back(e);
          }
          if (around.size() != 2) throw std::logic_error("marching cubes table: bad ambiguous face");
          pieces.push_back({{around[0], around[1]}, centre - corner_point(c)});
        }
      } else if (!crossings.empty()) {
        throw std::logic_error("marching cubes table: a face with an odd number of crossings");
      }
      for (auto [segment, m] : pieces) {
        const Vec3 direction = edge_middle(segment.to) - edge_middle(segment.from);
        if (dot(direction, cross(m, normal)) < 0) std::swap(segment.from, segment.to);
        segments.push_back(segment);
      }
    }
  }
  return segments;
}

// VTK's triangles per case (vtkMarchingCubesTriangleCases, VTK 9.1, BSD-3-Clause; the same table
// drives vtkMarchingCubes, vtkFlyingEdges3D and vtkDiscreteFlyingEdges3D), in this file's edge
// numbering, recorded by running vtkMarchingCubes on each 2x2x2 pattern at iso 0.5 (every vertex then
// sits at the middle of its edge, which names the edge). Taking VTK's triangles, not only its contour,
// is what makes the surface VTK's: a loop of 4 to 7 vertices on a non-planar contour can be filled in
// several ways, and each way is another surface (up to a tenth of a voxel apart).
constexpr std::int8_t kVtkTriangles[256][3 * kMaxCaseTriangles] = {
    {}, {0, 4, 8}, {0, 9, 5}, {5, 4, 8, 9, 5, 8}, {4, 1, 10}, {0, 1, 10, 8, 0, 10}, {5, 0, 9, 1, 10, 4},
    {5, 1, 10, 5, 10, 9, 9, 10, 8}, {5, 11, 1}, {0, 4, 8, 5, 11, 1}, {9, 11, 1, 0, 9, 1},
    {1, 4, 8, 1, 8, 11, 11, 8, 9}, {4, 5, 11, 10, 4, 11}, {0, 5, 11, 0, 11, 8, 8, 11, 10},
    {4, 0, 9, 4, 9, 10, 10, 9, 11}, {9, 11, 8, 11, 10, 8}, {2, 8, 6}, {2, 0, 4, 6, 2, 4}, {0, 9, 5, 8, 6, 2},
    {2, 9, 5, 2, 5, 6, 6, 5, 4}, {8, 6, 2, 4, 1, 10}, {10, 6, 2, 10, 2, 1, 1, 2, 0}, {9, 5, 0, 8, 6, 2, 1, 10, 4},
    {2, 10, 6, 9, 10, 2, 9, 1, 10, 9, 5, 1}, {5, 11, 1, 8, 6, 2}, {4, 6, 2, 4, 2, 0, 5, 11, 1},
    {9, 11, 1, 9, 1, 0, 8, 6, 2}, {1, 9, 11, 1, 6, 9, 1, 4, 6, 6, 2, 9}, {4, 5, 11, 4, 11, 10, 6, 2, 8},
    {5, 11, 10, 5, 10, 2, 5, 2, 0, 6, 2, 10}, {2, 8, 6, 9, 10, 0, 9, 11, 10, 10, 4, 0},
    {2, 10, 6, 2, 9, 10, 9, 11, 10}, {9, 2, 7}, {9, 2, 7, 0, 4, 8}, {0, 2, 7, 5, 0, 7}, {8, 2, 7, 8, 7, 4, 4, 7, 5},
    {9, 2, 7, 1, 10, 4}, {0, 1, 10, 0, 10, 8, 2, 7, 9}, {0, 2, 7, 0, 7, 5, 1, 10, 4},
    {1, 7, 5, 1, 8, 7, 1, 10, 8, 2, 7, 8}, {5, 11, 1, 9, 2, 7}, {4, 8, 0, 5, 11, 1, 2, 7, 9},
    {7, 11, 1, 7, 1, 2, 2, 1, 0}, {1, 7, 11, 4, 7, 1, 4, 2, 7, 4, 8, 2}, {11, 10, 4, 11, 4, 5, 9, 2, 7},
    {2, 7, 9, 0, 5, 8, 8, 5, 11, 8, 11, 10}, {7, 0, 2, 7, 10, 0, 7, 11, 10, 10, 4, 0}, {7, 8, 2, 7, 11, 8, 11, 10, 8},
    {9, 8, 6, 7, 9, 6}, {9, 0, 4, 9, 4, 7, 7, 4, 6}, {0, 8, 6, 0, 6, 5, 5, 6, 7}, {5, 4, 7, 4, 6, 7},
    {6, 7, 9, 6, 9, 8, 4, 1, 10}, {9, 6, 7, 9, 1, 6, 9, 0, 1, 1, 10, 6}, {1, 10, 4, 0, 8, 5, 5, 8, 6, 5, 6, 7},
    {10, 5, 1, 10, 6, 5, 6, 7, 5}, {9, 8, 6, 9, 6, 7, 11, 1, 5}, {11, 1, 5, 9, 0, 7, 7, 0, 4, 7, 4, 6},
    {8, 1, 0, 8, 7, 1, 8, 6, 7, 11, 1, 7}, {1, 7, 11, 1, 4, 7, 4, 6, 7}, {9, 8, 7, 8, 6, 7, 11, 4, 5, 11, 10, 4},
    {7, 0, 6, 7, 9, 0, 6, 0, 10, 5, 11, 0, 10, 0, 11}, {10, 0, 11, 10, 4, 0, 11, 0, 7, 8, 6, 0, 7, 0, 6},
    {10, 7, 11, 6, 7, 10}, {6, 10, 3}, {4, 8, 0, 10, 3, 6}, {0, 9, 5, 10, 3, 6}, {8, 9, 5, 8, 5, 4, 10, 3, 6},
    {6, 4, 1, 3, 6, 1}, {6, 8, 0, 6, 0, 3, 3, 0, 1}, {1, 3, 6, 1, 6, 4, 0, 9, 5},
    {5, 1, 3, 5, 3, 8, 5, 8, 9, 8, 3, 6}, {11, 1, 5, 3, 6, 10}, {5, 11, 1, 4, 8, 0, 3, 6, 10},
    {1, 0, 9, 1, 9, 11, 3, 6, 10}, {3, 6, 10, 1, 4, 11, 11, 4, 8, 11, 8, 9}, {11, 3, 6, 11, 6, 5, 5, 6, 4},
    {11, 3, 6, 5, 11, 6, 5, 6, 8, 5, 8, 0}, {0, 6, 4, 0, 11, 6, 0, 9, 11, 3, 6, 11}, {6, 11, 3, 6, 8, 11, 8, 9, 11},
    {3, 2, 8, 10, 3, 8}, {4, 10, 3, 4, 3, 0, 0, 3, 2}, {8, 10, 3, 8, 3, 2, 9, 5, 0},
    {9, 3, 2, 9, 4, 3, 9, 5, 4, 10, 3, 4}, {8, 4, 1, 8, 1, 2, 2, 1, 3}, {0, 1, 2, 2, 1, 3},
    {5, 0, 9, 1, 2, 4, 1, 3, 2, 2, 8, 4}, {5, 2, 9, 5, 1, 2, 1, 3, 2}, {3, 2, 8, 3, 8, 10, 1, 5, 11},
    {5, 11, 1, 4, 10, 0, 0, 10, 3, 0, 3, 2}, {2, 8, 10, 2, 10, 3, 0, 9, 1, 1, 9, 11},
    {11, 4, 9, 11, 1, 4, 9, 4, 2, 10, 3, 4, 2, 4, 3}, {8, 4, 5, 8, 5, 3, 8, 3, 2, 3, 5, 11},
    {11, 0, 5, 11, 3, 0, 3, 2, 0}, {2, 4, 3, 2, 8, 4, 3, 4, 11, 0, 9, 4, 11, 4, 9}, {11, 2, 9, 3, 2, 11},
    {2, 7, 9, 6, 10, 3}, {0, 4, 8, 2, 7, 9, 10, 3, 6}, {7, 5, 0, 7, 0, 2, 6, 10, 3},
    {10, 3, 6, 8, 2, 4, 4, 2, 7, 4, 7, 5}, {6, 4, 1, 6, 1, 3, 7, 9, 2}, {9, 2, 7, 0, 3, 8, 0, 1, 3, 3, 6, 8},
    {4, 1, 3, 4, 3, 6, 5, 0, 7, 7, 0, 2}, {3, 8, 1, 3, 6, 8, 1, 8, 5, 2, 7, 8, 5, 8, 7},
    {9, 2, 7, 11, 1, 5, 6, 10, 3}, {3, 6, 10, 5, 11, 1, 0, 4, 8, 2, 7, 9}, {6, 10, 3, 7, 11, 2, 2, 11, 1, 2, 1, 0},
    {4, 8, 2, 4, 2, 7, 4, 7, 1, 11, 1, 7, 10, 3, 6}, {9, 2, 7, 11, 3, 5, 5, 3, 6, 5, 6, 4},
    {5, 11, 3, 5, 3, 6, 5, 6, 0, 8, 0, 6, 9, 2, 7}, {2, 11, 0, 2, 7, 11, 0, 11, 4, 3, 6, 11, 4, 11, 6},
    {6, 11, 3, 6, 8, 11, 7, 11, 2, 2, 11, 8}, {3, 7, 9, 3, 9, 10, 10, 9, 8}, {4, 10, 3, 0, 4, 3, 0, 3, 7, 0, 7, 9},
    {0, 8, 10, 0, 10, 7, 0, 7, 5, 7, 10, 3}, {3, 4, 10, 3, 7, 4, 7, 5, 4}, {7, 9, 8, 7, 8, 1, 7, 1, 3, 4, 1, 8},
    {9, 3, 7, 9, 0, 3, 0, 1, 3}, {5, 8, 7, 5, 0, 8, 7, 8, 3, 4, 1, 8, 3, 8, 1}, {5, 3, 7, 1, 3, 5},
    {5, 11, 1, 9, 10, 7, 9, 8, 10, 10, 3, 7}, {0, 4, 10, 0, 10, 3, 0, 3, 9, 7, 9, 3, 5, 11, 1},
    {10, 7, 8, 10, 3, 7, 8, 7, 0, 11, 1, 7, 0, 7, 1}, {3, 4, 10, 3, 7, 4, 1, 4, 11, 11, 4, 7},
    {5, 3, 4, 5, 11, 3, 4, 3, 8, 7, 9, 3, 8, 3, 9}, {11, 0, 5, 11, 3, 0, 9, 0, 7, 7, 0, 3}, {0, 8, 4, 7, 11, 3},
    {11, 3, 7}, {11, 7, 3}, {0, 4, 8, 7, 3, 11}, {9, 5, 0, 7, 3, 11}, {5, 4, 8, 5, 8, 9, 7, 3, 11},
    {1, 10, 4, 11, 7, 3}, {10, 8, 0, 10, 0, 1, 11, 7, 3}, {0, 9, 5, 1, 10, 4, 7, 3, 11},
    {7, 3, 11, 5, 1, 9, 9, 1, 10, 9, 10, 8}, {5, 7, 3, 1, 5, 3}, {5, 7, 3, 5, 3, 1, 4, 8, 0},
    {9, 7, 3, 9, 3, 0, 0, 3, 1}, {7, 8, 9, 7, 1, 8, 7, 3, 1, 4, 8, 1}, {3, 10, 4, 3, 4, 7, 7, 4, 5},
    {0, 10, 8, 0, 7, 10, 0, 5, 7, 7, 3, 10}, {4, 3, 10, 0, 3, 4, 0, 7, 3, 0, 9, 7}, {3, 9, 7, 3, 10, 9, 10, 8, 9},
    {7, 3, 11, 2, 8, 6}, {2, 0, 4, 2, 4, 6, 3, 11, 7}, {5, 0, 9, 7, 3, 11, 8, 6, 2},
    {11, 7, 3, 5, 6, 9, 5, 4, 6, 6, 2, 9}, {4, 1, 10, 6, 2, 8, 11, 7, 3}, {7, 3, 11, 2, 1, 6, 2, 0, 1, 1, 10, 6},
    {0, 9, 5, 2, 8, 6, 1, 10, 4, 7, 3, 11}, {9, 5, 1, 9, 1, 10, 9, 10, 2, 6, 2, 10, 7, 3, 11},
    {3, 1, 5, 3, 5, 7, 2, 8, 6}, {5, 7, 1, 7, 3, 1, 4, 2, 0, 4, 6, 2}, {8, 6, 2, 9, 7, 0, 0, 7, 3, 0, 3, 1},
    {6, 9, 4, 6, 2, 9, 4, 9, 1, 7, 3, 9, 1, 9, 3}, {8, 6, 2, 4, 7, 10, 4, 5, 7, 7, 3, 10},
    {7, 10, 5, 7, 3, 10, 5, 10, 0, 6, 2, 10, 0, 10, 2}, {0, 9, 7, 0, 7, 3, 0, 3, 4, 10, 4, 3, 8, 6, 2},
    {3, 9, 7, 3, 10, 9, 2, 9, 6, 6, 9, 10}, {11, 9, 2, 3, 11, 2}, {2, 3, 11, 2, 11, 9, 0, 4, 8},
    {11, 5, 0, 11, 0, 3, 3, 0, 2}, {8, 5, 4, 8, 3, 5, 8, 2, 3, 3, 11, 5}, {11, 9, 2, 11, 2, 3, 10, 4, 1},
    {0, 1, 8, 1, 10, 8, 2, 11, 9, 2, 3, 11}, {4, 1, 10, 0, 3, 5, 0, 2, 3, 3, 11, 5},
    {3, 5, 2, 3, 11, 5, 2, 5, 8, 1, 10, 5, 8, 5, 10}, {5, 9, 2, 5, 2, 1, 1, 2, 3},
    {4, 8, 0, 5, 9, 1, 1, 9, 2, 1, 2, 3}, {0, 2, 1, 2, 3, 1}, {8, 1, 4, 8, 2, 1, 2, 3, 1},
    {9, 2, 3, 9, 3, 4, 9, 4, 5, 10, 4, 3}, {8, 5, 10, 8, 0, 5, 10, 5, 3, 9, 2, 5, 3, 5, 2},
    {4, 3, 10, 4, 0, 3, 0, 2, 3}, {3, 8, 2, 10, 8, 3}, {6, 3, 11, 6, 11, 8, 8, 11, 9},
    {0, 4, 6, 0, 6, 11, 0, 11, 9, 3, 11, 6}, {11, 6, 3, 5, 6, 11, 5, 8, 6, 5, 0, 8}, {11, 6, 3, 11, 5, 6, 5, 4, 6},
    {1, 10, 4, 11, 8, 3, 11, 9, 8, 8, 6, 3}, {1, 6, 0, 1, 10, 6, 0, 6, 9, 3, 11, 6, 9, 6, 11},
    {5, 0, 8, 5, 8, 6, 5, 6, 11, 3, 11, 6, 1, 10, 4}, {10, 5, 1, 10, 6, 5, 11, 5, 3, 3, 5, 6},
    {5, 3, 1, 5, 8, 3, 5, 9, 8, 8, 6, 3}, {1, 9, 3, 1, 5, 9, 3, 9, 6, 0, 4, 9, 6, 9, 4}, {6, 0, 8, 6, 3, 0, 3, 1, 0},
    {6, 1, 4, 3, 1, 6}, {8, 3, 9, 8, 6, 3, 9, 3, 5, 10, 4, 3, 5, 3, 4}, {0, 5, 9, 10, 6, 3},
    {6, 0, 8, 6, 3, 0, 4, 0, 10, 10, 0, 3}, {6, 3, 10}, {10, 11, 7, 6, 10, 7}, {10, 11, 7, 10, 7, 6, 8, 0, 4},
    {7, 6, 10, 7, 10, 11, 5, 0, 9}, {11, 7, 6, 11, 6, 10, 9, 5, 8, 8, 5, 4}, {1, 11, 7, 1, 7, 4, 4, 7, 6},
    {8, 0, 1, 8, 1, 7, 8, 7, 6, 11, 7, 1}, {9, 5, 0, 7, 4, 11, 7, 6, 4, 4, 1, 11},
    {9, 1, 8, 9, 5, 1, 8, 1, 6, 11, 7, 1, 6, 1, 7}, {10, 1, 5, 10, 5, 6, 6, 5, 7},
    {0, 4, 8, 5, 6, 1, 5, 7, 6, 6, 10, 1}, {9, 7, 6, 9, 6, 1, 9, 1, 0, 1, 6, 10},
    {6, 1, 7, 6, 10, 1, 7, 1, 9, 4, 8, 1, 9, 1, 8}, {5, 7, 4, 4, 7, 6}, {0, 6, 8, 0, 5, 6, 5, 7, 6},
    {9, 4, 0, 9, 7, 4, 7, 6, 4}, {9, 6, 8, 7, 6, 9}, {7, 2, 8, 7, 8, 11, 11, 8, 10},
    {7, 2, 0, 7, 0, 10, 7, 10, 11, 10, 0, 4}, {0, 9, 5, 8, 11, 2, 8, 10, 11, 11, 7, 2},
    {11, 2, 10, 11, 7, 2, 10, 2, 4, 9, 5, 2, 4, 2, 5}, {1, 11, 7, 4, 1, 7, 4, 7, 2, 4, 2, 8},
    {7, 1, 11, 7, 2, 1, 2, 0, 1}, {4, 1, 11, 4, 11, 7, 4, 7, 8, 2, 8, 7, 0, 9, 5},
    {7, 1, 11, 7, 2, 1, 5, 1, 9, 9, 1, 2}, {1, 5, 7, 1, 7, 8, 1, 8, 10, 2, 8, 7},
    {0, 10, 2, 0, 4, 10, 2, 10, 7, 1, 5, 10, 7, 10, 5}, {0, 7, 1, 0, 9, 7, 1, 7, 10, 2, 8, 7, 10, 7, 8},
    {9, 7, 2, 1, 4, 10}, {8, 7, 2, 8, 4, 7, 4, 5, 7}, {0, 7, 2, 5, 7, 0}, {8, 7, 2, 8, 4, 7, 9, 7, 0, 0, 7, 4},
    {9, 7, 2}, {2, 6, 10, 2, 10, 9, 9, 10, 11}, {0, 4, 8, 2, 6, 9, 9, 6, 10, 9, 10, 11},
    {5, 10, 11, 5, 2, 10, 5, 0, 2, 6, 10, 2}, {4, 2, 5, 4, 8, 2, 5, 2, 11, 6, 10, 2, 11, 2, 10},
    {1, 11, 9, 1, 9, 6, 1, 6, 4, 6, 9, 2}, {9, 6, 11, 9, 2, 6, 11, 6, 1, 8, 0, 6, 1, 6, 0},
    {4, 11, 6, 4, 1, 11, 6, 11, 2, 5, 0, 11, 2, 11, 0}, {5, 1, 11, 8, 2, 6}, {2, 6, 10, 9, 2, 10, 9, 10, 1, 9, 1, 5},
    {9, 2, 6, 9, 6, 10, 9, 10, 5, 1, 5, 10, 0, 4, 8}, {10, 2, 6, 10, 1, 2, 1, 0, 2},
    {10, 2, 6, 10, 1, 2, 8, 2, 4, 4, 2, 1}, {2, 5, 9, 2, 6, 5, 6, 4, 5}, {2, 5, 9, 2, 6, 5, 0, 5, 8, 8, 5, 6},
    {2, 4, 0, 6, 4, 2}, {2, 6, 8}, {9, 8, 11, 11, 8, 10}, {4, 9, 0, 4, 10, 9, 10, 11, 9},
    {0, 11, 5, 0, 8, 11, 8, 10, 11}, {4, 11, 5, 10, 11, 4}, {1, 8, 4, 1, 11, 8, 11, 9, 8}, {9, 1, 11, 0, 1, 9},
    {1, 8, 4, 1, 11, 8, 0, 8, 5, 5, 8, 11}, {5, 1, 11}, {5, 10, 1, 5, 9, 10, 9, 8, 10},
    {4, 9, 0, 4, 10, 9, 5, 9, 1, 1, 9, 10}, {0, 10, 1, 8, 10, 0}, {4, 10, 1}, {5, 8, 4, 9, 8, 5}, {0, 5, 9},
    {0, 8, 4}, {},
};

// The cube edges of triangle t of `pattern` in VTK's table.
std::vector<std::array<int, 3>> vtk_triangles(int pattern) {
  std::vector<std::array<int, 3>> triangles;
  const std::int8_t* e = kVtkTriangles[pattern];
  for (int t = 0; t < kMaxCaseTriangles && e[0] != e[1]; ++t, e += 3)  // a zero-filled rest ends the row
    triangles.push_back({e[0], e[1], e[2]});
  return triangles;
}

// VTK's triangles of `pattern`, checked against what the watertightness argument needs (see the
// header): (1) every triangle edge that bounds the case's surface is a segment of the face contours
// derived here, in the same direction, and every segment is such an edge once (so neighbouring cubes
// meet along the same segments and the orientation is from inside to outside); (2) no edge shared
// by two triangles joins two vertices of one face (it would lie in that face, where the neighbour
// cube could use it too). VTK's table passes both for all 256 cases; a failure is a broken table.
CubeCase checked_case(int pattern) {
  const std::vector<std::array<int, 3>> triangles = vtk_triangles(pattern);
  if (static_cast<int>(triangles.size()) > kMaxCaseTriangles) throw std::logic_error("marching cubes table: too many triangles");
  std::vector<Segment> segments = face_segments(pattern);
  std::vector<std::pair<int, int>> directed;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) directed.emplace_back(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]);
  auto count = [&](int a, int b) { return std::count(directed.begin(), directed.end(), std::pair<int, int>{a, b}); };
  std::size_t boundary = 0;
  for (const auto& [a, b] : directed) {
    if (count(b, a) == 1) {
      if (share_face(a, b) && a < b)
        throw std::logic_error("marching cubes table: case " + std::to_string(pattern) + " has a diagonal inside a face");
      continue;
    }
    ++boundary;
    const bool is_segment = std::any_of(segments.begin(), segments.end(), [&](const Segment& s) { return s.from == a && s.to == b; });
    if (!is_segment || count(a, b) != 1)
      throw std::logic_error("marching cubes table: case " + std::to_string(pattern) + " does not follow its face contours");
  }
  if (boundary != segments.size())
    throw std::logic_error("marching cubes table: case " + std::to_string(pattern) + " misses a face contour");
  CubeCase result;
  for (const auto& t : triangles) {
    for (int c = 0; c < 3; ++c)
      result.edges[static_cast<std::size_t>(3 * result.n_triangles + c)] = static_cast<std::uint8_t>(t[static_cast<std::size_t>(c)]);
    ++result.n_triangles;
  }
  return result;
}

}  // namespace

std::array<int, 2> edge_corners(int edge) {
  const int axis = edge / 4, q = edge % 4;
  const auto others = other_axes(axis);
  std::array<int, 3> c{0, 0, 0};
  c[static_cast<std::size_t>(others[0])] = q & 1;
  c[static_cast<std::size_t>(others[1])] = q >> 1;
  const int lower = c[0] + 2 * c[1] + 4 * c[2];
  return {lower, lower + (1 << axis)};
}

const std::array<CubeCase, 256>& cube_cases() {
  static const std::array<CubeCase, 256> table = [] {
    std::array<CubeCase, 256> cases;
    for (int pattern = 0; pattern < 256; ++pattern) cases[static_cast<std::size_t>(pattern)] = checked_case(pattern);
    return cases;
  }();
  return table;
}

}  // namespace core::mc
