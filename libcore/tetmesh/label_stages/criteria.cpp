// The sizes and angles of a mesh: from the element size in voxels unless given in millimetres.

#include "libcore/tetmesh/label_stages/criteria.h"

#include <algorithm>
#include <cmath>

namespace core::label_stages {

using detail::LabelBlock;

// Per voxel of element size (of the smallest spacing): at size 2 the frog's (1 mm voxels) 2, 0.4, 3 mm.
constexpr double kFacetSizePerSize = 1, kFacetDistancePerSize = 0.2, kCellSizePerSize = 1.5;

MeshCriteria resolve_criteria(const LabelMeshParams& p, double voxel, double scale) {
  MeshCriteria c;
  c.size = p.size * scale;
  c.facet_angle = p.facet_angle;
  c.facet_size = (p.facet_size > 0 ? p.facet_size : kFacetSizePerSize * p.size * voxel) * scale;
  c.facet_distance = (p.facet_distance > 0 ? p.facet_distance : kFacetDistancePerSize * p.size * voxel) * scale;
  c.cell_radius_edge = p.cell_radius_edge;
  c.cell_size = (p.cell_size > 0 ? p.cell_size : kCellSizePerSize * p.size * voxel) * scale;
  for (const auto& [label, size] : p.label_cell_size) c.label_cell_size[label] = size * scale;
  c.grading = p.grading;
  c.max_cell_factor = p.max_cell_factor;
  return c;
}

detail::CgalCriteria cgal_criteria(const MeshCriteria& m, const Selection& s, double thin_size, double thin_part_size,
                                   double surface_error) {
  const LabelBlock& b = s.block;
  detail::CgalCriteria criteria;
  criteria.facet_angle = m.facet_angle;
  criteria.facet_size = m.facet_size;
  criteria.facet_distance = m.facet_distance;
  criteria.cell_radius_edge = m.cell_radius_edge;
  criteria.cell_size.assign(s.label_of.size(), m.cell_size);
  for (std::size_t sub = 1; sub < s.label_of.size(); ++sub) {
    const auto it = m.label_cell_size.find(s.label_of[sub]);
    if (it != m.label_cell_size.end()) criteria.cell_size[sub] = it->second;
  }
  // Only the surface sampling is finer on thin parts: a sheet is found once its two sides carry
  // surface points; finer cells or a tighter distance there multiplied the tets (and Lloyd's time)
  // several times.
  criteria.fine_facet_distance = m.facet_distance;
  criteria.fine_cell_size = m.cell_size;
  if (thin_size > 0) criteria.fine_facet_size = std::min(m.facet_size, thin_size);
  if (thin_part_size > 0) criteria.thin_part_facet_size = std::min(m.facet_size, thin_part_size);
  criteria.grading = m.grading * std::min({b.spacing[0], b.spacing[1], b.spacing[2]});  // depth is in voxels
  criteria.max_cell_factor = m.max_cell_factor;
  double diagonal = 0;
  for (std::size_t a = 0; a < 3; ++a) diagonal += std::pow((b.size[a] - 1) * b.spacing[a], 2);
  criteria.relative_error_bound = 2 * surface_error / std::sqrt(diagonal);  // CGAL's is of the half diagonal
  return criteria;
}

detail::CgalQualityPlan quality_plan(const LabelMeshParams& params) {
  detail::CgalQualityPlan plan;
  plan.lloyd_iterations = params.lloyd_iterations;
  // CGAL's optional phases: perturbation passes at the bounds asked for (0 = as far as it goes) and
  // exudation; no target means neither. Our sliver removal follows each try.
  plan.perturb_bounds.clear();
  if (params.min_dihedral > 0)
    for (const double bound : params.perturb_ladder)
      if (bound <= params.min_dihedral) plan.perturb_bounds.push_back(bound);
  plan.exude_bound = params.min_dihedral > 0 && params.exude ? params.min_dihedral : -1;
  plan.phase_time_limit = params.phase_time_limit;
  return plan;
}

}  // namespace core::label_stages
