// vol2tet's mesher around CGAL, as stages of one job each (libcore/tetmesh/label_stages/): the
// options checked, the labels selected, their components (the small ones dropped), thin parts,
// seeds, the criteria, the tries with other seeds (coarsened until max_tets fits), the mesh and its
// boundary, and what the tets cover.

#include "libcore/tetmesh/label_mesher.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "libcore/tetmesh/label_stages/assembly.h"
#include "libcore/tetmesh/label_stages/components.h"
#include "libcore/tetmesh/label_stages/coverage.h"
#include "libcore/tetmesh/label_stages/criteria.h"
#include "libcore/tetmesh/label_stages/label_function.h"
#include "libcore/tetmesh/label_stages/run_length.h"
#include "libcore/tetmesh/label_stages/seeds.h"
#include "libcore/tetmesh/label_stages/selection.h"
#include "libcore/tetmesh/label_stages/thickness.h"
#include "libcore/tetmesh/label_stages/tries.h"
#include "libcore/util/seconds_since.h"

namespace core {

namespace {

using namespace label_stages;

constexpr int kMaxSizeRounds = 10;  // meshes made to fit max_tets at most
// Labels with at least this fraction of their voxels thin have their voxel volume kept (the frog's
// blood and nerve: 24% and 23%; its other labels 1-8%, within 1.4% of their volume as they are).
constexpr double kMinThinFraction = 0.15;
// The exact-volume strengths' excess, 1.6 times: the mesh's facets are chords of the function's
// curved surface, inside it, and on one- and two-voxel vessels cut off more again. The frog's blood
// alone: -4.8% of its voxels with gain 1, -1.6% with 1.6, 0.0% with 2; nerve -3.3%, 0.0%, +1.3%.
// 1.6 keeps the mean distance to the labels' marching-cubes surface (itself about 6% smaller than
// the voxels on vessels) at 0.12 mm, where 2 makes it 0.13.
constexpr double kStrengthGain = 1.6;
// The facet size on the thin parts of labels that are not thin labels (thickness.h), in voxels: a
// sheet or rim is found once both its sides carry surface points, and the voxel check finds the
// rest. The frog's stomach alone: 12% fewer tets than at 1 voxel, Hausdorff max 0.97 mm both ways;
// on vessels (blood) 1.4 voxels cut their sections to -2.4% of the voxel volume.
constexpr double kThinPartSize = 1.4;

// Everything made from the volume before CGAL runs: the block, its components and thin parts, the seeds.
struct Prepared {
  Selection selection;
  Components components;
  std::vector<bool> is_dropped;
  ThinParts thin;
  Seeds seeds;
};

Prepared prepare(const Volume& volume, const LabelMeshParams& params, const std::string& name,
                 LabelMeshResult& result) {
  Prepared p;
  const std::vector<std::int32_t> labels = labels_to_mesh(volume, params, name, result.is_mask);
  p.selection = select_labels(volume, labels, result.is_mask);
  p.components = find_components(p.selection.block, /*of_background=*/false);
  p.is_dropped = drop_small_components(p.selection.block, p.components, params.min_component);
  p.thin = find_thin_parts(p.selection.block, p.components, p.selection.label_of.size(), params);
  if (params.keep_voxel_volume) {
    p.selection.block.strength = voxel_strengths(p.selection.block, kMinThinFraction);
    p.selection.block.strength_gain = kStrengthGain;
  }
  p.seeds = make_seeds(p.selection.block, p.components, p.is_dropped, p.thin.is_thin, params.threads);
  p.thin.is_thin.clear();
  p.thin.is_thin.shrink_to_fit();
  result.seeds = p.seeds.points.size();
  result.cavities = p.seeds.cavities;
  return p;
}

}  // namespace

std::string labels_present_text(const Volume& volume) {
  std::string text;
  for (const auto& [label, count] : volume.label_counts()) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text.empty() ? "none" : text;
}

LabelMeshResult mesh_labels(const Volume& volume, const LabelMeshParams& given, const std::string& name) {
  const LabelMeshParams params = resolved_label_mesh_params(given);
  LabelMeshResult result;
  const auto prepare_start = std::chrono::steady_clock::now();
  Prepared p = prepare(volume, params, name, result);
  const GridGeometry& g = volume.geometry();
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  result.thin_size = p.thin.thin_label_voxels > 0 ? (params.thin_size > 0 ? params.thin_size : voxel) : 0;
  result.thin_part_size =
      p.thin.voxels > p.thin.thin_label_voxels ? (params.thin_size > 0 ? params.thin_size : kThinPartSize * voxel) : 0;
  result.surface_error = params.surface_error > 0 ? params.surface_error : voxel / 100;
  result.prepare_seconds = seconds_since(prepare_start);

  // The component ids wait as runs while CGAL's triangulation is built (run_length.h).
  const Runs component_ids = encode_runs(p.components.id);
  std::vector<std::int32_t>().swap(p.components.id);
  // Coarser and coarser (every size by one factor) until the mesh has at most max_tets tets: the
  // count goes as the inverse cube of the size inside and the inverse square on the surface, so
  // a factor of the excess' cube root, a little more, fits within a few rounds.
  double scale = 1;
  for (int round = 0;; ++round) {
    result.criteria = resolve_criteria(params, voxel, scale);
    result.criteria.min_dihedral = params.min_dihedral;
    result.criteria.max_dihedral = params.max_dihedral;
    const detail::CgalCriteria criteria =
        cgal_criteria(result.criteria, p.selection, result.thin_size, result.thin_part_size, result.surface_error);
    for (std::size_t n = p.seeds.component_seeds; n < p.seeds.points.size(); ++n)
      p.seeds.points[n].min_spacing =
          0.7 * (result.thin_size > 0 ? criteria.fine_facet_size : criteria.thin_part_facet_size);
    result.tries.clear();
    BestTry best = run_tries(p.selection, g, criteria, p.seeds.points, params, result.surface_error, result);
    const std::size_t tets = best.mesh.tets.size();
    result.size_rounds = round + 1;
    if (params.max_tets == 0 || tets <= params.max_tets || round == kMaxSizeRounds - 1) {
      result.initial_points = best.mesh.initial_points;
      assemble(best, p.selection, result);
      p.components.id = decode_runs(component_ids);
      const std::vector<std::size_t> covered = covered_voxels(best.mesh, p.selection.block, p.components);
      const std::vector<ComponentDistance> distances =
          component_distances(best.mesh, p.selection.block, p.components, p.is_dropped, params.threads);
      summarise(p.selection, p.components, p.is_dropped, p.thin, covered, distances, best.mesh.tet_subdomain, g,
                result);
      break;
    }
    scale *= std::max(1.1, 1.05 * std::cbrt(static_cast<double>(tets) / static_cast<double>(params.max_tets)));
  }
  return result;
}

}  // namespace core
