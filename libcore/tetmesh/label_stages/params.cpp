// vol2tet's options, checked once, each against its one range; the tool's help states the same ranges.

#include <cmath>
#include <string>

#include "libcore/errors.h"
#include "libcore/tetmesh/label_mesher.h"

namespace core {

namespace {

void check_range(bool is_ok, const std::string& what) {
  if (!is_ok) throw UsageError(what);
}

std::string number(double x) {
  std::string text = std::to_string(x);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

void check_label_mesh_params(const LabelMeshParams& p) {
  const auto positive_or_derived = [](double x) { return x == 0 || (x > 0 && std::isfinite(x)); };
  const std::string derived = " must be a positive number of millimetres (0 = from the element size), got ";
  check_range(p.size > 0 && std::isfinite(p.size),
              "element size must be a positive number of voxels, got " + number(p.size));
  check_range(positive_or_derived(p.facet_size), "facet size" + derived + number(p.facet_size));
  check_range(positive_or_derived(p.facet_distance), "facet distance" + derived + number(p.facet_distance));
  check_range(positive_or_derived(p.cell_size), "cell size" + derived + number(p.cell_size));
  for (const auto& [label, size] : p.label_cell_size)
    check_range(size > 0 && std::isfinite(size), "cell size of label " + std::to_string(label) +
                                                     " must be a positive number of millimetres, got " + number(size));
  check_range(p.grading >= 0 && p.grading <= 1, "grading must be in [0, 1], got " + number(p.grading));
  check_range(p.max_cell_factor >= 1 && std::isfinite(p.max_cell_factor),
              "maximum cell factor must be at least 1, got " + number(p.max_cell_factor));
  check_range(p.facet_angle > 0 && p.facet_angle <= 30,
              "facet angle must be in (0, 30] degrees, got " + number(p.facet_angle));
  check_range(p.cell_radius_edge >= 1 && std::isfinite(p.cell_radius_edge),
              "cell radius-edge ratio must be at least 1, got " + number(p.cell_radius_edge));
  check_range(p.min_dihedral >= 0 && p.min_dihedral <= 60,
              "minimum dihedral angle must be in [0, 60] degrees, got " + number(p.min_dihedral));
  check_range(
      p.max_dihedral == 0 || (p.max_dihedral >= 90 && p.max_dihedral <= 180),
      "maximum dihedral angle must be in [90, 180] degrees (0 = 180 - the minimum), got " + number(p.max_dihedral));
  check_range(p.tries >= 1, "tries must be at least 1, got " + std::to_string(p.tries));
  check_range(p.lloyd_iterations >= 0, "Lloyd iterations must not be negative");
  check_range(p.shape_passes >= 0, "shape passes must not be negative");
  for (const double bound : p.perturb_ladder)
    check_range(bound >= 0 && bound < 70, "perturbation bounds must be in [0, 70) degrees, got " + number(bound));
  check_range(p.phase_time_limit >= 0, "time limit must not be negative");
  check_range(p.thin_size >= 0 && std::isfinite(p.thin_size),
              "thin size must not be negative, got " + number(p.thin_size));
  check_range(p.surface_error >= 0 && std::isfinite(p.surface_error),
              "surface error must not be negative, got " + number(p.surface_error));
  check_range(p.threads >= 1, "threads must be at least 1");
}

LabelMeshParams resolved_label_mesh_params(const LabelMeshParams& given) {
  check_label_mesh_params(given);
  LabelMeshParams params = given;
  if (params.max_dihedral == 0) params.max_dihedral = 180 - params.min_dihedral;
  return params;
}

}  // namespace core
