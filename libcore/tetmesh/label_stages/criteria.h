#pragma once
//! \file Internal to vol2tet's mesher: the criteria a mesh is made with.

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/selection.h"

namespace core::label_stages {

//! The sizes in millimetres: those given, else from the element size in voxels of `voxel` mm; all
//! times `scale` (the coarsening towards max_tets).
MeshCriteria resolve_criteria(const LabelMeshParams& p, double voxel, double scale);

//! CGAL's criteria for the subdomains of `s`: `thin_size` on the thin parts of thin labels,
//! `thin_part_size` on those of other labels (0 = none of them).
detail::CgalCriteria cgal_criteria(const MeshCriteria& m, const Selection& s, double thin_size, double thin_part_size,
                                   double surface_error);

//! CGAL's optional phases (Lloyd, perturbation, exudation) as asked for.
detail::CgalQualityPlan quality_plan(const LabelMeshParams& params);

}  // namespace core::label_stages
