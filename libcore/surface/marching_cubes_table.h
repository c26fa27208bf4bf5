#pragma once
//! \file The marching-cubes case table: for each of the 256 inside/outside patterns of a cube's
//! corners, the triangles (as cube edges) that separate the inside corners from the outside ones.
//!
//! Numbering, in a cube's own index space (x, y, z in {0, 1}):
//! - corner c = x + 2 y + 4 z; bit c of a case is set when corner c is inside (value >= iso).
//! - edge e = 4 a + q runs along axis a = e / 4 from its lower corner to the corner one step further
//!   along a; q numbers the two other axes (b < c) as q = [coordinate b] + 2 [coordinate c]. So the
//!   x edges are 0..3 (q = y + 2 z), the y edges 4..7 (q = x + 2 z), the z edges 8..11 (q = x + 2 y).
//!
//! The triangles are VTK's (vtkMarchingCubesTriangleCases, the table of vtkMarchingCubes and of the
//! flying-edges filters), so the surface is VTK's surface, not only its vertices. They are checked
//! when the table is built against a contour derived independently (marching_cubes_table.cpp): on
//! a face whose inside corners are diagonal (an ambiguous face), the contour cuts off the inside
//! corners (they stay separated). A face's contour then depends on that face's four corners only,
//! so the two cubes sharing a face agree on it and the surface has no cracks. Every case's triangles
//! must bound exactly that contour, in its direction (outward orientation), and no edge between two
//! of its triangles may join two vertices of one face (such a diagonal would lie in the face, where
//! the neighbouring cube could use it as well: an edge with four triangles). VTK's table meets both
//! in all 256 cases. For a right-handed index space the triangles' normal (b - a) x (c - a) points
//! from inside to outside.

#include <array>
#include <cstdint>

namespace core::mc {

constexpr int kMaxCaseTriangles = 5;  //!< the most triangles any case has

struct CubeCase {
  std::uint8_t n_triangles = 0;
  //! Edges of triangle t: edges[3 t], edges[3 t + 1], edges[3 t + 2].
  std::array<std::uint8_t, 3 * kMaxCaseTriangles> edges{};
};

//! The 256 cases, checked on first use (thread-safe, microseconds).
const std::array<CubeCase, 256>& cube_cases();

//! The two corners of edge e, lower first.
std::array<int, 2> edge_corners(int edge);

}  // namespace core::mc
