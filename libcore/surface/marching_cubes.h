#pragma once
//! \file Marching cubes: the isosurface of a voxel volume, on the lattice of voxel centres, in world
//! millimetres (through the volume's GridGeometry: spacing, origin and direction cosines).
//!
//! - Inside is value >= iso, as in VTK (vtkMarchingCubes, vtkFlyingEdges3D); with a label, inside is
//!   value == label and the surface is the `iso` level of that label's 0/1 indicator (0.5: half way
//!   between voxel centres, as vtkDiscreteFlyingEdges3D puts it).
//! - Vertices are interpolated linearly along lattice edges from the lower voxel, as VTK does, one
//!   vertex per lattice edge; so on the same data, spacing and origin the vertices are VTK's.
//! - The case table (marching_cubes_table.h) is VTK's: the same triangles per case, so on the same
//!   data the surface is VTK's (vtkMarchingCubes, vtkFlyingEdges3D, vtkDiscreteFlyingEdges3D). That
//!   table separates the inside corners of ambiguous faces and never joins two vertices of one face
//!   by a diagonal (checked when the table is built), so the surface is watertight and edge-manifold
//!   on any input: closed wherever it does not meet the border of the volume (`pad` closes it there
//!   too).
//! - Triangles face from inside to outside for either handedness of the grid transform (they are
//!   flipped when its determinant is negative), so a closed surface encloses a positive volume.
//! - A value exactly equal to iso puts the vertices of all the lattice edges leaving that voxel centre
//!   on the centre itself. As in vtkMarchingCubes, those vertices are merged into one and the triangles
//!   that became zero-area are removed. Where that would pinch the surface (two sheets meeting only at
//!   that point: a non-manifold vertex in VTK's output) the sheets are cut apart into separate tips at
//!   the same position instead; where even that cannot keep the surface manifold, the vertices stay
//!   apart with their zero-area triangles (both counted in MarchingCubesStats; degenerate_collapse.h).
//! - The volume is swept in slabs of voxel planes on `threads` threads, each slab reading only the
//!   box around the selected voxels (dense values of that box, one slab at a time); slabs are joined
//!   in order, so the output does not depend on the thread count.
//!
//! \bug Triangles that are zero-area for another reason (three vertices exactly collinear, at
//!   particular interpolation values) are kept.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "libcore/cli/progress.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume_blocks.h"

namespace core {

class Volume;

struct IsoSurfaceParams {
  //! Inside is value >= iso. With `label`: the level of the label's indicator, in (0, 1).
  double iso = 0.5;
  //! Inside is value == label (any value but 0, the background).
  std::optional<std::int32_t> label;
  //! Surround the volume by one voxel outside the surface, so that the surface closes where it meets
  //! the border. The padding voxels hold the background 0, or when 0 is itself inside (iso <= 0) the
  //! volume's smallest value (iso - 1 when that is inside too).
  bool pad = false;
  int threads = 1;  //!< worker threads (the result does not depend on them)
  //! Cube layers per slab, 0 = about 4 MB of voxels per slab (the result does not depend on it).
  int slab_layers = 0;

  VoxelSelection selection() const { return {iso, label}; }
};

struct MarchingCubesStats {
  IndexBox domain;                          //!< the voxels swept (padding included), empty when none
  std::size_t merged_vertices = 0;          //!< vertices at a voxel centre whose value is iso, merged away or
                                            //!< removed with a surface that shrank to that point
  std::size_t removed_triangles = 0;        //!< zero-area triangles removed with them
  std::size_t kept_degenerate_triangles = 0;  //!< zero-area triangles kept to stay manifold
  std::size_t split_points = 0;             //!< voxel centres where a pinch was cut into separate tips
};

//! \brief Checks that `params` select a surface in `volume`.
//! \throw InputError when the label is 0 or absent ("label 7 is not in the volume (labels present:
//!   1, 2, 14)"), when iso is not finite, outside (0, 1) with a label, above the largest value
//!   (nothing inside) or, without padding, at or below the smallest (everything inside)
void check_iso_params(const Volume& volume, const IsoSurfaceParams& params);

//! \brief The marching-cubes isosurface of `volume` (see the file comment).
//! \throw InputError as check_iso_params; ProcessingError beyond 2^31 - 1 vertices or triangles
SurfaceMesh marching_cubes(const Volume& volume, const IsoSurfaceParams& params, MarchingCubesStats* stats = nullptr,
                           Progress progress = {});

//! \brief The same on a dense volume (values of `volume.image`, or of `volume.labels`).
//! \throw InputError when the value array does not match the geometry, or as check_iso_params
SurfaceMesh marching_cubes(const DenseVolume& volume, const IsoSurfaceParams& params, MarchingCubesStats* stats = nullptr,
                           Progress progress = {});

}  // namespace core
