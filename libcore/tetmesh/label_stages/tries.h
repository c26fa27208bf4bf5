#pragma once
//! \file Internal to vol2tet's mesher: tries with other seeds until the dihedral range is met.

#include <array>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/selection.h"
#include "libcore/volume/volume.h"

namespace core::label_stages {

//! The mesh of one try in world coordinates, positive tets, with its extreme dihedral angles.
struct WorldMesh {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> tets;
  bool is_mirrored = false;
  double min_dihedral = 0, max_dihedral = 0;
};

struct BestTry {
  detail::CgalMesh mesh;
  WorldMesh world;
};

//! \brief Tries: the first that reaches the wanted range ends them; otherwise the best one is kept.
//!   A try that CGAL stops (its refinement asserted "already inserted on surface" on the whole frog
//!   for one seed) is reported and the next seed tried. Appends to `result.tries`, sets `best_try`.
//! \pre `params` resolved (max_dihedral set)
//! \throw ProcessingError when no try gives a tet
BestTry run_tries(const Selection& s, const GridGeometry& g, const detail::CgalCriteria& criteria,
                  const std::vector<detail::CgalSeed>& seeds, const LabelMeshParams& params, double surface_error,
                  LabelMeshResult& result);

}  // namespace core::label_stages
