// vol2tet: tetrahedral meshes straight from a label volume (CGAL Mesh_3 on the labelled image), every
// component seeded, thin parts refined, and a minimum dihedral angle reached by exudation and our
// sliver removal (optionally Lloyd and CGAL's perturbation before), retried with other seeds.

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "formats/ply.h"
#include "formats/tetgen.h"
#include "formats/vdb.h"
#include "formats/vtk_legacy.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/io/atomic_output.h"
#include "libcore/io/log.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/quality_report.h"
#include "libcore/tetmesh/tet_quality.h"
#include "libcore/util/peak_memory.h"
#include "libcore/util/seconds_since.h"
#include "libcore/util/thread_limit.h"
#include "libcore/volume/volume.h"

namespace {

// The library's defaults are the tool's, and it checks every range of its parameters
// (core::check_label_mesh_params); the spec checks only what a parameter's type cannot hold.
const core::LabelMeshParams kDefaults;

core::cli::Spec spec() {
  return core::cli::Spec("vol2tet",
                         "tetrahedral mesh straight from a label volume (CGAL Mesh_3), at a minimum dihedral angle")
      .input("input", "volume (.vdb, '-' = stdin): a 'labels' grid (dcm2vol), or a 0/255 mask (volseg) as label 1")
      .output(
          "basename of the outputs OUT.node, OUT.ele, OUT.face (boundary and interface faces, normals into the "
          "mesh, marker = label), OUT.vtk and OUT.surf.ply (the boundary, per-face region/region2); or one file in the "
          "format of its extension (.inp, .bdf, .cdb, .msh, .feb, .vtu, .mesh: see tet2fem) and OUT.surf.ply")
      .list("label", "label to mesh, repeatable or comma-separated (default: the only label of the volume)")
      .flag("all-labels", "mesh every label of the volume as one conforming mesh (region attribute = label)")
      .option("size", kDefaults.size,
              "element size in voxels (of the smallest spacing), > 0; the sizes below that are 0 "
              "follow it: facet size = size, facet distance = 0.2 size, cell size = 1.5 size voxels")
      .option("max-tets", 0,
              "at most this many tets: every size is coarsened by one factor until the mesh fits, the "
              "size used is reported (0 = no bound)",
              core::cli::at_least(0))
      .option("facet-angle", kDefaults.facet_angle, "lower bound on surface triangle angles, degrees, in (0, 30]")
      .option("facet-size", 0.0, "upper bound on surface Delaunay ball radii, mm (0 = from --size)")
      .option("facet-distance", 0.0,
              "upper bound on the distance of surface triangles to the label boundary, mm "
              "(0 = from --size)")
      .option("cell-radius-edge", kDefaults.cell_radius_edge,
              "upper bound on tet circumradius / shortest edge, at least 1")
      .list("cell-size",
            "upper bound on tet circumradii, mm (default: from --size); L=S sets it for label L, repeatable")
      .option("grading", kDefaults.grading,
              "growth of the cell size with the distance to the nearest tissue boundary, mm per mm, in [0, 1] "
              "(0 = uniform): fewer tets inside big tissues, the same sizes at the boundary (few on the frog, whose "
              "tets lie "
              "mostly at the surface: 0.8% fewer on the whole frog at 0.5)")
      .option("max-cell-factor", kDefaults.max_cell_factor,
              "graded cells stop at this multiple of the cell size, at least 1")
      .option("min-dihedral", kDefaults.min_dihedral,
              "wanted minimum dihedral angle, degrees, in [0, 60]: the sliver "
              "removal (and --exude) aim at it")
      .option("max-dihedral", kDefaults.max_dihedral,
              "wanted maximum dihedral angle, degrees, in [90, 180] (180 = none; 0 = 180 - "
              "--min-dihedral, 150 at its default): the sliver removal improves the worse end of each tet")
      .option("shape-passes", kDefaults.shape_passes,
              "passes of shape smoothing (optimal Delaunay positions, kept where "
              "they raise the radius ratio) before the sliver removal")
      .option("tries", kDefaults.tries,
              "runs with seeds --seed, --seed+1, ... until --min-dihedral and --max-dihedral "
              "are met; the best is kept (at least 1)")
      .option("seed", 0, "first seed (the initial surface points' ray directions)", core::cli::at_least(0))
      .option("perturb", "",
              "sliver bounds of CGAL's perturbation passes before the sliver removal, degrees, comma-separated "
              "(0 = as far as it goes; default none: slow, and our sliver removal reaches the target "
              "faster)")
      .flag("no-sliver-removal", "no edge removal, flips and vertex smoothing at the end (CGAL's phases only)")
      .flag("exude",
            "CGAL's sliver exudation at --min-dihedral before the sliver removal (can run for very long: over "
            "20 min on the frog's lung)")
      .option("lloyd", kDefaults.lloyd_iterations,
              "CGAL's Lloyd smoothing iterations before the sliver removal (0 = "
              "none; 20 raise the mean alpha by about 0.04 at 2-4 times the time)")
      .option("time-limit", 0.0,
              "seconds per optimisation phase of a try (0 = none); a limit makes the result depend "
              "on the machine's speed")
      .option("min-component", 0, "drop connected components (6-connected) of fewer voxels, reported as dropped",
              core::cli::at_least(0))
      .option("thin-size", 0.0,
              "facet size on parts 1-2 voxels thick, mm (0 = the smallest voxel spacing on labels that are at "
              "least 15% such parts, vessels; 1.4 times it on the others' sheets and rims)")
      .flag("no-thin", "no finer sizes on thin parts")
      .flag("plain-labels",
            "the labels' surface at the 0.5 level of trilinear indicators, as marching cubes puts it, "
            "instead of keeping thin labels' voxel volume (a one-voxel vessel then keeps 61% of its section)")
      .option("surface-error", 0.0, "error of surface points, mm (0 = 1/100 of the smallest voxel spacing)")
      .flag("no-vtk", "do not write OUT.vtk")
      .flag("ascii", "write OUT.vtk and OUT.surf.ply as ASCII instead of binary")
      .example("vol2tet frog.vdb --label 14 -o spleen")
      .example("vol2tet frog.vdb --all-labels --cell-size 4 --cell-size 11=2 -o frog --json")
      .example("vol2tet mask.vdb -o tissue --min-dihedral 15 --tries 3");
}

// A size of --cell-size; its range is checked with the others (core::check_label_mesh_params).
double parse_size(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw core::UsageError("--" + option + " wants a number, got '" + text + "'");
  return value;
}

std::int32_t parse_label(const std::string& text) {
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < INT32_MIN || value > INT32_MAX)
    throw core::UsageError("--label wants a whole number, got '" + text + "'");
  if (value == 0) throw core::UsageError("--label 0 is the background, not a label");
  return static_cast<std::int32_t>(value);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    items.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return items;
    start = comma + 1;
  }
}

core::LabelMeshParams mesh_params(const core::cli::Args& args, const core::Volume& volume, const std::string& where) {
  core::LabelMeshParams p;
  p.size = args.get<double>("size");
  p.max_tets = static_cast<std::size_t>(args.get<int>("max-tets"));
  p.facet_angle = args.get<double>("facet-angle");
  p.facet_size = args.get<double>("facet-size");
  p.facet_distance = args.get<double>("facet-distance");
  p.cell_radius_edge = args.get<double>("cell-radius-edge");
  for (const std::string& item : args.list("cell-size")) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      p.cell_size = parse_size("cell-size", item);
    } else {
      p.label_cell_size[parse_label(item.substr(0, eq))] = parse_size("cell-size", item.substr(eq + 1));
    }
  }
  p.grading = args.get<double>("grading");
  p.max_cell_factor = args.get<double>("max-cell-factor");
  p.min_dihedral = args.get<double>("min-dihedral");
  p.max_dihedral = args.get<double>("max-dihedral");
  p.shape_passes = args.get<int>("shape-passes");
  p.tries = args.get<int>("tries");
  p.seed = static_cast<unsigned>(args.get<int>("seed"));
  p.lloyd_iterations = args.get<int>("lloyd");
  p.perturb_ladder.clear();
  for (const std::string& item : split_commas(args.get<std::string>("perturb"))) {
    char* end = nullptr;
    const double bound = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
      throw core::UsageError("--perturb wants angles separated by commas, got '" + item + "'");
    p.perturb_ladder.push_back(bound);
  }
  p.sliver_removal = !args.flag("no-sliver-removal");
  p.exude = args.flag("exude");
  p.phase_time_limit = args.get<double>("time-limit");
  p.min_component = static_cast<std::size_t>(args.get<int>("min-component"));
  p.thin_sizing = !args.flag("no-thin");
  p.keep_voxel_volume = !args.flag("plain-labels");
  p.thin_size = args.get<double>("thin-size");
  p.surface_error = args.get<double>("surface-error");
  p.threads = args.threads();

  std::vector<std::string> items;
  for (const std::string& given : args.list("label"))
    for (const std::string& item : split_commas(given)) items.push_back(item);
  for (const std::string& item : items) p.labels.push_back(parse_label(item));
  if (args.flag("all-labels") && !p.labels.empty())
    throw core::UsageError("--all-labels and --label exclude each other");
  if (volume.kind() == core::VolumeKind::labels && p.labels.empty() && !args.flag("all-labels")) {
    const auto counts = volume.label_counts();
    if (counts.size() > 1)
      throw core::UsageError("a volume of several labels needs --label or --all-labels (labels present: " +
                                 core::labels_present_text(volume) + ")",
                             {where});
  }
  return p;
}

// OUT.node/.ele/.face, OUT.vtk and OUT.surf.ply for a TetGen basename, or the one file of the format
// -o names (a deck: OUT.inp ...) and OUT.surf.ply beside it; committed together, so a failure leaves none.
nlohmann::json write_outputs(const core::cli::Args& args, const core::LabelMeshResult& result,
                             const formats::MesherOutput& out) {
  core::io::OutputSet outputs;
  const std::string& basename = out.basename;
  nlohmann::json written = nlohmann::json::array();
  if (!out.is_tetgen) {
    for (const auto& file : formats::write_tet_mesh(result.mesh, out.path, outputs, {false, args.provenance()}))
      written.push_back(file);
  } else {
    formats::TetgenWriteOptions tetgen;
    tetgen.provenance = args.provenance();
    tetgen.first_index = 1;
    formats::write_tetgen_mesh(result.mesh, basename, outputs, tetgen);
    written = {basename + ".node", basename + ".ele", basename + ".face"};
  }
  if (out.is_tetgen && !args.flag("no-vtk")) {
    formats::VtkWriteOptions vtk;
    vtk.is_binary = !args.flag("ascii");
    vtk.provenance = args.provenance();
    formats::write_vtk_tets(result.mesh, outputs.add(basename + ".vtk", vtk.is_binary).stream(), vtk);
    written.push_back(basename + ".vtk");
  }
  formats::PlyWriteOptions ply;
  ply.is_ascii = args.flag("ascii");
  ply.provenance = args.provenance();
  formats::write_ply(result.boundary, outputs.add(basename + ".surf.ply", !ply.is_ascii).stream(), ply);
  outputs.commit_all();
  written.push_back(basename + ".surf.ply");
  return written;
}

nlohmann::json statistic(const core::Statistic& s) { return {{"min", s.min}, {"mean", s.mean}, {"max", s.max}}; }

void run(const core::cli::Args& args, core::cli::Report& report) {
  // --threads bounds TBB's pool too, which OpenVDB's reading uses.
  const core::ThreadLimit thread_limit(args.threads());
  const std::string& input = args.input();
  const std::string where = input == "-" ? "stdin" : input;
  const formats::MesherOutput out = formats::mesher_output(args.output());
  nlohmann::json timing;
  const auto run_start = std::chrono::steady_clock::now();
  auto start = run_start;
  const core::Volume volume = formats::read_vdb(input);
  timing["read"] = core::seconds_since(start);
  const core::LabelMeshParams params = mesh_params(args, volume, where);

  start = std::chrono::steady_clock::now();
  core::LabelMeshResult result = core::mesh_labels(volume, params, where);
  result.mesh.region_names = core::fem::segment_names(volume.metadata());
  const double mesh_seconds = core::seconds_since(start);
  timing["prepare"] = result.prepare_seconds;
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& t : result.tries)
    for (const auto& phase : t.phases) phases[phase.name] = phases.value(phase.name, 0.0) + phase.seconds;
  timing["mesh_phases"] = phases;
  timing["mesh"] = mesh_seconds;

  start = std::chrono::steady_clock::now();
  core::QualityOptions quality_options;
  quality_options.threads = args.threads();
  quality_options.with_face_angles = false;
  const core::QualityReport quality = core::measure_quality(result.mesh, quality_options);
  timing["quality"] = core::seconds_since(start);
  start = std::chrono::steady_clock::now();
  const nlohmann::json written = write_outputs(args, result, out);
  timing["write"] = core::seconds_since(start);

  nlohmann::json labels = nlohmann::json::object();
  std::size_t lost = 0;
  for (const auto& l : result.labels) {
    nlohmann::json lost_parts = nlohmann::json::array(), dropped = nlohmann::json::array();
    nlohmann::json partly_lost = nlohmann::json::array(), each = nlohmann::json::array();
    double hausdorff_max = 0;
    for (const auto& c : result.components) {
      if (c.label != l.label) continue;
      const double fraction = static_cast<double>(c.voxels_covered) / static_cast<double>(c.voxels);
      // Infinite (the label has no triangle) is null in JSON.
      const nlohmann::json distance =
          std::isfinite(c.hausdorff_max) ? nlohmann::json(c.hausdorff_max) : nlohmann::json();
      nlohmann::json entry = {{"voxels", c.voxels},
                              {"voxels_covered", c.voxels_covered},
                              {"covered", fraction},
                              {"hausdorff_max", distance},
                              {"farthest", {c.farthest.x, c.farthest.y, c.farthest.z}},
                              {"position", {c.position.x, c.position.y, c.position.z}},
                              {"dropped", c.is_dropped},
                              {"partly_lost", c.is_partly_lost}};
      if (!c.is_dropped) hausdorff_max = std::max(hausdorff_max, c.hausdorff_max);
      each.push_back(entry);
      if (c.is_partly_lost) {
        entry.erase("dropped");
        entry.erase("partly_lost");
        partly_lost.push_back(entry);
        core::log::warn("label " + std::to_string(l.label) + ": a component of " + std::to_string(c.voxels) +
                        " voxels at (" + core::cli::format_number(c.position.x, 4) + ", " +
                        core::cli::format_number(c.position.y, 4) + ", " + core::cli::format_number(c.position.z, 4) +
                        ") mm is partly lost: " + core::cli::format_number(100 * fraction, 3) +
                        "% of its voxels covered, its surface up to " + core::cli::format_number(c.hausdorff_max, 3) +
                        " mm from the mesh at (" + core::cli::format_number(c.farthest.x, 4) + ", " +
                        core::cli::format_number(c.farthest.y, 4) + ", " + core::cli::format_number(c.farthest.z, 4) +
                        ") (" + where + ")");
      }
      if (c.is_meshed) continue;
      const nlohmann::json part = {{"voxels", c.voxels}, {"position", {c.position.x, c.position.y, c.position.z}}};
      if (c.is_dropped) {
        dropped.push_back(part);
        continue;
      }
      lost_parts.push_back(part);
      ++lost;
      core::log::warn("label " + std::to_string(l.label) + ": a component of " + std::to_string(c.voxels) +
                      " voxels at (" + core::cli::format_number(c.position.x, 4) + ", " +
                      core::cli::format_number(c.position.y, 4) + ", " + core::cli::format_number(c.position.z, 4) +
                      ") mm was not meshed (" + where + ")");
    }
    labels[std::to_string(l.label)] = {
        {"voxels", l.voxels},
        {"components", l.components},
        {"components_meshed", l.components_meshed},
        {"components_dropped", l.components_dropped},
        {"components_lost", lost_parts},
        {"dropped", dropped},
        {"thin_voxels", l.thin_voxels},
        {"components_partly_lost", partly_lost},
        {"component_list", each},
        {"hausdorff_max", std::isfinite(hausdorff_max) ? nlohmann::json(hausdorff_max) : nlohmann::json()},
        {"voxels_covered", l.voxels_covered},
        {"covered", l.voxels > 0 ? static_cast<double>(l.voxels_covered) / static_cast<double>(l.voxels) : 0.0},
        {"volume_error", l.voxel_volume > 0 ? l.volume / l.voxel_volume - 1 : 0.0},
        {"tets", l.tets},
        {"volume", l.volume},
        {"voxel_volume", l.voxel_volume}};
  }
  nlohmann::json tries = nlohmann::json::array();
  for (const auto& t : result.tries) {
    nlohmann::json p = nlohmann::json::object();
    for (const auto& phase : t.phases) p[phase.name] = phase.seconds;
    const core::SliverRemovalStats& r = t.sliver_removal;
    const nlohmann::json removal = {{"min_before", r.min_before},
                                    {"min_after", r.min_after},
                                    {"max_before", r.max_before},
                                    {"max_after", r.max_after},
                                    {"shape_moves", r.shape_moves},
                                    {"below_before", r.below_before},
                                    {"below_after", r.below_after},
                                    {"edge_removals", r.edge_removals},
                                    {"face_flips", r.face_flips},
                                    {"vertex_moves", r.vertex_moves},
                                    {"surface_vertex_moves", r.surface_vertex_moves},
                                    {"boundary_flips", r.boundary_flips},
                                    {"interface_flips", r.interface_flips},
                                    {"vertex_insertions", r.vertex_insertions},
                                    {"passes", r.passes},
                                    {"shape_passes", r.shape_passes},
                                    {"shape_seconds", r.shape_seconds},
                                    {"removal_seconds", r.removal_seconds}};
    nlohmann::json entry = {{"seed", t.seed},
                            {"min_dihedral", t.min_dihedral},
                            {"max_dihedral", t.max_dihedral},
                            {"tets", t.tets},
                            {"seconds", t.seconds},
                            {"phases", p},
                            {"probe_points", t.probe_points},
                            {"sliver_removal", removal}};
    if (!t.error.empty()) {
      entry["error"] = t.error;
      core::log::warn("try with seed " + std::to_string(t.seed) + " failed: " + t.error + " (" + where + ")");
    }
    tries.push_back(entry);
  }
  const core::MeshTry& best = result.tries[result.best_try];
  if (best.max_dihedral > result.criteria.max_dihedral)
    core::log::warn("maximum dihedral angle " + core::cli::format_number(best.max_dihedral, 4) + " deg after " +
                    std::to_string(result.tries.size()) + " tries, above --max-dihedral " +
                    core::cli::format_number(result.criteria.max_dihedral) + " (" + where + ")");
  if (best.min_dihedral < params.min_dihedral)
    core::log::warn("minimum dihedral angle " + core::cli::format_number(best.min_dihedral, 4) + " deg after " +
                    std::to_string(result.tries.size()) + " tries, below --min-dihedral " +
                    core::cli::format_number(params.min_dihedral) + " (" + where + ")");

  report.add("input", where);
  report.add("mask", result.is_mask);
  const core::MeshCriteria& used = result.criteria;
  nlohmann::json label_cell_size = nlohmann::json::object();
  for (const auto& [label, size] : used.label_cell_size) label_cell_size[std::to_string(label)] = size;
  report.add("criteria", nlohmann::json{{"size", used.size},
                                        {"size_rounds", result.size_rounds},
                                        {"facet_angle", used.facet_angle},
                                        {"facet_size", used.facet_size},
                                        {"facet_distance", used.facet_distance},
                                        {"cell_radius_edge", used.cell_radius_edge},
                                        {"cell_size", used.cell_size},
                                        {"label_cell_size", label_cell_size},
                                        {"grading", used.grading},
                                        {"max_cell_factor", used.max_cell_factor},
                                        {"min_dihedral", params.min_dihedral},
                                        {"max_dihedral", used.max_dihedral},
                                        {"surface_error", result.surface_error},
                                        {"thin_size", result.thin_size},
                                        {"thin_part_size", result.thin_part_size}});
  report.add("points", result.mesh.n_points());
  report.add("tets", result.mesh.n_tets());
  report.add("faces", result.mesh.faces.size());
  report.add("surface_triangles", result.boundary.n_triangles());
  report.add("min_dihedral_target", params.min_dihedral);
  report.add("min_dihedral_achieved", best.min_dihedral);
  report.add("max_dihedral_target", result.criteria.max_dihedral);
  report.add("max_dihedral_achieved", best.max_dihedral);
  report.add("tries", result.tries.size());
  report.add("seed", best.seed);
  report.add("try_results", tries);
  report.add("seeds", result.seeds);
  report.add("cavities", result.cavities);
  report.add("initial_points", result.initial_points);
  report.add("labels", labels);
  report.add("components_lost", lost);
  report.add("min_dihedral", statistic(quality.min_dihedral));
  report.add("max_dihedral", statistic(quality.max_dihedral));
  report.add("alpha", statistic(quality.alpha));
  report.add("beta", statistic(quality.beta));
  report.add("radius_edge", statistic(quality.radius_edge));
  report.add("volume", quality.total_volume);
  report.add("inverted", quality.inverted);
  report.add("degenerate", quality.degenerate);
  report.add("timing", timing);
  report.add("seconds", core::seconds_since(run_start));
  report.add("peak_memory_bytes", core::peak_memory_bytes());
  report.add("outputs", written);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
