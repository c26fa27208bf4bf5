#pragma once
//! \file The isosurface through OpenVDB: a narrow-band level set rebuilt from the volume at the iso
//! value (tools::levelSetRebuild: the volume's isosurface meshed, then its signed distance), meshed by
//! tools::volumeToMesh, whose adaptivity merges cells on flat parts into larger polygons. Quads are
//! split along their shorter diagonal.
//!
//! What is inside follows IsoSurfaceParams as for marching cubes (value >= iso, or the `iso` level of
//! a label's indicator), in world millimetres through the volume's geometry, triangles facing outward
//! for either handedness. The sparse grid holds the background beyond the volume's extent, so the
//! surface is always closed there, as marching cubes with `pad`.
//!
//! \bug OpenVDB's meshers are dual methods (vertices inside cells), so vertices are not VTK's and the
//!   surface lies up to about half a voxel from the marching-cubes one on thin features; adaptive
//!   meshing may leave a few non-manifold or inconsistent edges (check the topology report).

#include "libcore/surface/marching_cubes.h"

namespace core {

struct VdbMesherParams {
  double adaptivity = 0;  //!< 0 (uniform, one polygon per crossing lattice edge) .. 1 (fewest polygons)
};

//! \brief The OpenVDB isosurface of `volume` (see the file comment); `params.pad` is implied.
//! \throw InputError as check_iso_params; UsageError when the background 0 is inside (iso <= 0), which
//!   a sparse grid cannot mesh; ProcessingError when OpenVDB fails
SurfaceMesh vdb_isosurface(const Volume& volume, const IsoSurfaceParams& params, const VdbMesherParams& mesher = {});

}  // namespace core
