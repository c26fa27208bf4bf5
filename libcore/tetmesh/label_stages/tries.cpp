// One try = CGAL's refinement then our sliver removal; tries with other seeds until the angles are met.

#include "libcore/tetmesh/label_stages/tries.h"

#include <algorithm>
#include <chrono>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_stages/criteria.h"
#include "libcore/tetmesh/label_stages/label_function.h"
#include "libcore/tetmesh/label_stages/spatial_order.h"
#include "libcore/tetmesh/sliver_removal.h"
#include "libcore/tetmesh/tet_quality.h"
#include "libcore/util/seconds_since.h"

namespace core::label_stages {

using detail::CgalMesh;
using detail::LabelBlock;

namespace {

WorldMesh to_world(const CgalMesh& m, const Selection& s, const GridGeometry& g) {
  WorldMesh w;
  w.points.reserve(m.points.size());
  for (const Vec3& p : m.points)
    w.points.push_back(
        g.to_world(p.x / g.spacing[0] + s.first[0], p.y / g.spacing[1] + s.first[1], p.z / g.spacing[2] + s.first[2]));
  const auto& d = g.direction;
  const double det =
      d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) + d[2] * (d[3] * d[7] - d[4] * d[6]);
  w.is_mirrored = det < 0;
  w.tets = m.tets;
  if (w.is_mirrored)
    for (auto& t : w.tets) std::swap(t[1], t[2]);
  w.min_dihedral = m.tets.empty() ? 0 : 180;
  w.max_dihedral = 0;
  for (const auto& t : w.tets) {
    const TetMetrics q =
        tet_metrics(w.points[static_cast<std::size_t>(t[0])], w.points[static_cast<std::size_t>(t[1])],
                    w.points[static_cast<std::size_t>(t[2])], w.points[static_cast<std::size_t>(t[3])]);
    w.min_dihedral = std::min(w.min_dihedral, q.volume > 0 ? q.min_dihedral : 0.0);
    w.max_dihedral = std::max(w.max_dihedral, q.volume > 0 ? q.max_dihedral : 180.0);
  }
  return w;
}

// How far a mesh's worst dihedral angle is from the wanted range, as the sliver removal measures it.
double range_quality(const WorldMesh& w, const LabelMeshParams& p) {
  return p.max_dihedral < 180 ? std::min(w.min_dihedral, p.min_dihedral + p.max_dihedral - w.max_dihedral)
                              : w.min_dihedral;
}

void improve_try(CgalMesh& m, MeshTry& mesh_try, const LabelBlock& b, const LabelMeshParams& params,
                 double facet_distance, double surface_error) {
  const auto removal_start = std::chrono::steady_clock::now();
  SliverRemovalOptions removal;
  removal.target = params.min_dihedral;
  removal.max_target = params.max_dihedral;
  removal.shape_passes = params.shape_passes;
  removal.subdomain_at = [&b](const Vec3& local) { return detail::subdomain_at(b, local); };
  removal.projection_tolerance = surface_error;
  // Twice the facet distance: Mesh_3 bounds it at the surface Delaunay balls' centres, we along
  // a new triangle's normal from its centroid, which overestimates on tilted triangles.
  removal.max_surface_distance = 2 * facet_distance;
  // Half the facet distance: each move may leave its vertex's old place that far from the surface,
  // and moves add up; with 0.2 mm on the frog's 1 mm voxels no tissue's surface lost more than 0.9
  // mm, against 1.3 mm unbounded, for a mean alpha 0.005 lower.
  removal.max_vertex_drift = 0.5 * facet_distance;
  // The labelled domain has no creases of its own (its bends come from voxels, and Mesh_3 5.5
  // protects no features): every vertex on one patch may slide on it. Creases left fixed kept
  // slivers on 1-2 voxel specks of the whole frog.
  removal.crease_angle = 180;
  removal.threads = params.threads;
  order_spatially(m, b);
  std::vector<BoundaryTriangle> boundary;
  mesh_try.sliver_removal = remove_slivers(m.points, m.tets, m.tet_subdomain, removal, &boundary);
  m.facets.clear();
  m.facet_inner.clear();
  m.facet_outer.clear();
  for (const BoundaryTriangle& f : boundary) {
    m.facets.push_back(f.corners);
    m.facet_inner.push_back(f.inner);
    m.facet_outer.push_back(f.outer);
  }
  const double seconds = seconds_since(removal_start);
  if (params.shape_passes > 0) m.phases.push_back({"shape", mesh_try.sliver_removal.shape_seconds});
  m.phases.push_back({"sliver_removal", seconds - mesh_try.sliver_removal.shape_seconds});
}

}  // namespace

BestTry run_tries(const Selection& s, const GridGeometry& g, const detail::CgalCriteria& criteria,
                  const std::vector<detail::CgalSeed>& seeds, const LabelMeshParams& params, double surface_error,
                  LabelMeshResult& result) {
  const detail::CgalQualityPlan plan = quality_plan(params);
  BestTry best;
  std::string last_error;
  for (int t = 0; t < params.tries; ++t) {
    const auto start = std::chrono::steady_clock::now();
    MeshTry mesh_try;
    mesh_try.seed = params.seed + static_cast<unsigned>(t);
    CgalMesh m;
    try {
      m = detail::cgal_mesh_labels(s.block, criteria, seeds, plan, mesh_try.seed);
    } catch (const ProcessingError& e) {
      mesh_try.error = last_error = e.what();
      mesh_try.seconds = seconds_since(start);
      result.tries.push_back(mesh_try);
      continue;
    }
    if ((params.min_dihedral > 0 || params.max_dihedral < 180) && params.sliver_removal)
      improve_try(m, mesh_try, s.block, params, criteria.facet_distance, surface_error);
    WorldMesh w = to_world(m, s, g);
    mesh_try.min_dihedral = w.min_dihedral;
    mesh_try.max_dihedral = w.max_dihedral;
    mesh_try.tets = m.tets.size();
    for (const auto& phase : m.phases) mesh_try.phases.push_back({phase.name, phase.seconds});
    mesh_try.probe_points = m.probe_points;
    mesh_try.seconds = seconds_since(start);
    result.tries.push_back(mesh_try);
    const bool is_better =
        !m.tets.empty() && (best.mesh.tets.empty() || range_quality(w, params) > range_quality(best.world, params));
    if (is_better) {
      best.mesh = std::move(m);
      best.world = std::move(w);
      result.best_try = result.tries.size() - 1;
    }
    if (!best.mesh.tets.empty() && range_quality(best.world, params) >= params.min_dihedral) break;
  }
  if (best.mesh.tets.empty())
    throw ProcessingError(last_error.empty() ? "CGAL Mesh_3 produced no tetrahedron" : last_error);
  return best;
}

}  // namespace core::label_stages
