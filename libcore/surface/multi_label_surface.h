#pragma once
//! \file One surface for several labels at once (vol2surf --all-labels): every
//! interface between two labels, or between a label and the background, as one
//! sheet of triangles with `region` = the larger label of its two sides and
//! `region2` = the other (0 = outside), oriented from `region` towards
//! `region2`, as vol2tet's boundary surface.
//!
//! Method: marching cubes on the lattice of voxel centres, as the single-label
//! surface (marching_cubes.h), with a rule for the cubes where three or more
//! labels meet, and where two labels' own surfaces part.
//! - A cube whose eight corners hold two labels, and no face with each label
//!   on a diagonal, is the marching-cubes case of the larger label's indicator
//!   at 0.5 (VTK's table): its triangles are exactly that label's single-label
//!   surface there, and the other label's too, as no face is ambiguous.
//! - Every other cube (three or more labels, or two with an ambiguous face,
//!   where the larger label keeps its corners apart and the smaller one's own
//!   surface would join them) is cut from its faces: on each face the contour
//!   separating the face's labels runs through the midpoints of its edges (a
//!   face with two labels as a marching-cubes face, the larger label's corners
//!   cut off on ambiguous faces; a face with two labels on one diagonal and
//!   the background on the other (A 0 B 0) keeps the background joined and
//!   cuts A's and B's corners off as their own surfaces do; any other face
//!   with three or four labels meets at one point: the point of the face
//!   nearest, in the largest distance, to every face label's own contour
//!   (junction_point.h), the same from the cube on the other side).
//! - Inside such a cube each junction curve and each interface is its own
//!   patch: two meeting points with the same three labels are joined by a
//!   junction curve through an inner point nearest to the three labels' own
//!   marching-cubes surfaces in the cube, and each pair of labels' boundary
//!   loop (its face segments and the junction curves along it) is fanned from
//!   an inner point nearest to the two labels' own surfaces (the background's
//!   own surface is that of all labels together, and counts a quarter: the
//!   gap between the labels' own surfaces goes to the background first, so
//!   each label's volume stays nearer its own surface's). An inner
//!   point that brings its labels less than 0.05 mm nearer is left out (a
//!   straight curve; a patch triangulated from its loop). Where the meeting
//!   points do not pair up that simply (a face with four labels, a triple on
//!   other than two or four faces) or the patches would cross or fold (tested
//!   with exact predicates, cube by cube), each connected piece of the cube's
//!   face contours is fanned from one point nearest to its labels' own
//!   surfaces, or, if that crosses, from the mean of its edge midpoints. So
//!   each label's part of the surface keeps near its own single-label surface
//!   (one point at a cube's centre is 0.6396 mm from a corner's triangle at
//!   1 x 1 x 1.5 mm voxels), and the surface is free of intersections where
//!   the faces' contours are: triangles of two cubes meet only on their
//!   shared face's contour, which both draw alike.
//! - Edges where three or more labels meet (junction edges) are the junction
//!   curves' edges; they are non-manifold edges of the surface (three or more
//!   triangles), each triangle once: interfaces are never doubled.
//! The volume is surrounded by background, so every boundary is closed. Labels
//! not selected count as background. The result does not depend on anything but
//! the voxels and the selection.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace core {

class Volume;

struct MultiLabelParams {
  std::vector<std::int32_t> labels;  //!< labels to surface; empty = every label of the volume
};

struct MultiLabelStats {
  std::vector<std::int32_t> labels;  //!< the labels surfaced, ascending
  std::size_t two_label_cubes = 0;   //!< cubes with two labels (by the table unless a face is ambiguous)
  std::size_t junction_cubes = 0;    //!< cubes with three or more labels, cut from their faces
};

//! \brief The multi-label surface of a labels volume (see the file comment), in
//! world mm. \throw InputError when the volume does not hold labels, a selected
//! label is absent or 0 (naming
//!   the labels present), or nothing is selected; ProcessingError beyond 2^31 -
//!   1 vertices
SurfaceMesh multi_label_surface(const Volume& volume, const MultiLabelParams& params, MultiLabelStats* stats = nullptr);

}  // namespace core
