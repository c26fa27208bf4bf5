#pragma once
//! \file One surface for several labels at once (vol2surf --all-labels): every
//! interface between two labels, or between a label and the background, as one
//! sheet of triangles with `region` = the larger label of its two sides and
//! `region2` = the other (0 = outside), oriented from `region` towards
//! `region2`, as vol2tet's boundary surface.
//!
//! Method: marching cubes on the lattice of voxel centres, as the single-label
//! surface (marching_cubes.h), with a rule for the cubes where three or more
//! labels meet.
//! - A cube whose eight corners hold two labels is the marching-cubes case of
//! the larger label's
//!   indicator at 0.5 (VTK's table): its triangles are exactly those of that
//!   label's single-label surface, and the other label's up to the ambiguous
//!   faces, where the larger label's corners stay separated.
//! - A cube with three or more labels is cut from its faces: on each face the
//! contour separating
//!   the face's labels runs through the midpoints of its edges (a face with two
//!   labels as a marching-cubes face, the same rule on ambiguous faces; a face
//!   with two labels on one diagonal and the background on the other (A 0 B 0)
//!   keeps the background joined and cuts A's and B's corners off as their own
//!   surfaces do, so A and B do not meet there; any other face with three or
//!   four labels meets at one point, the mean of its edge midpoints, shared
//!   with the cube on the other side). Each connected piece
//!   of the cube's face contours is joined to one new point inside the cube,
//!   the mean of its edge midpoints, by a fan of triangles. A face's contour
//!   depends on that face's corners only, so neighbouring cubes agree and every
//!   label's boundary is closed.
//! - Edges where three or more labels meet (junction edges) are the fan edges
//! from a cube's point
//!   to a face's meeting point; they are non-manifold edges of the surface
//!   (three or more triangles), each triangle once: interfaces are never
//!   doubled.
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
  std::size_t two_label_cubes = 0;   //!< cubes meshed by the marching-cubes table
  std::size_t junction_cubes = 0;    //!< cubes with three or more labels, cut from their faces
};

//! \brief The multi-label surface of a labels volume (see the file comment), in
//! world mm. \throw InputError when the volume does not hold labels, a selected
//! label is absent or 0 (naming
//!   the labels present), or nothing is selected; ProcessingError beyond 2^31 -
//!   1 vertices
SurfaceMesh multi_label_surface(const Volume& volume, const MultiLabelParams& params, MultiLabelStats* stats = nullptr);

}  // namespace core
