#pragma once
//! \file Each material of a multi-material surface (material_check.h) brought to a given volume,
//! interfaces kept shared: after smoothing (which shrinks), or for marching cubes' loss on thin
//! parts (a one-voxel vessel's surface encloses about 6% less than its voxels).
//!
//! Every material m gets one normal offset p_m (mm; the outside has 0). A face between r and r2,
//! oriented from r towards r2, is pushed by p_r - p_r2 along its normal; a vertex moves by the
//! area-weighted mean of its faces' pushes, unless it is fixed (so a vertex of one interface moves along that
//! interface's normal, and a junction vertex by the mean of its sheets'). Every vertex is moved
//! once, whatever number of faces share it: the interfaces stay one sheet. The offsets solve
//! "each material's enclosed volume = its target": the volumes are cubic in the offsets and nearly
//! linear at the small offsets needed, so Newton steps on the exact linear term (the Jacobian at
//! the start) converge in two or three steps.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "libcore/surface/surface_mesh.h"

namespace core {

struct MaterialVolumeChange {
  std::int32_t label = 0;
  double before = 0;  //!< enclosed volume before, mm^3
  double target = 0;  //!< asked (its volume before when no target was given)
  double after = 0;
  double offset = 0;  //!< p_m, mm: positive grows the material into its neighbours
};

struct VolumeRestoreResult {
  std::vector<MaterialVolumeChange> materials;  //!< ascending by label
  std::size_t steps = 0;                        //!< Newton steps taken
  double max_displacement = 0;                  //!< largest vertex move, mm
  bool is_capped = false;                       //!< an offset was limited to max_offset
};

//! \brief Moves the vertices of `mesh` so that each material with a target encloses that volume
//!   (see the file comment); materials without a target keep the volume they have. Labels of
//!   `targets` not in the surface are ignored.
//! \param max_offset bound on |p_m| (mm), 0 = none; a material held there misses its target
//! \param fixed per vertex, or empty: vertices that do not move (junction corners, which the
//!   smoothing keeps too)
//! \pre is_multi_material(mesh), every material's boundary closed and consistently oriented
//! \throw InputError when a target is not positive
VolumeRestoreResult restore_material_volumes(SurfaceMesh& mesh, const std::map<std::int32_t, double>& targets,
                                             double max_offset = 0, const std::vector<char>& fixed = {});

}  // namespace core
