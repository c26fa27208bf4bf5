// surf2tet: constrained Delaunay tetrahedralization with quality refinement of a closed surface
// (the thesis' step 4, TetGen -pq1.414), through TetGen's library interface.

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "formats/tetgen.h"
#include "formats/vtk_legacy.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/io/atomic_output.h"
#include "libcore/io/log.h"
#include "libcore/surface/material_check.h"
#include "libcore/surface/self_intersections.h"
#include "libcore/surface/shell_nesting.h"
#include "libcore/surface/surface_repair.h"
#include "libcore/tetmesh/material_plc.h"
#include "libcore/tetmesh/meshable_surface.h"
#include "libcore/tetmesh/surface_plc.h"
#include "libcore/tetmesh/tet_regions.h"
#include "libcore/tetmesh/tetrahedralize.h"
#include "libcore/util/peak_memory.h"
#include "libcore/util/seconds_since.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("surf2tet",
                         "tetrahedral mesh of a closed surface (TetGen: constrained Delaunay, quality refinement)")
      .input("input", "closed surface (.ply, '-' = stdin), or a TetGen .poly/.smesh")
      .output(
          "basename of the outputs OUT.node, OUT.ele, OUT.face (boundary faces, normals pointing into the "
          "mesh as TetGen writes them) and OUT.vtk; or one file in the format of its extension (.inp, .bdf, "
          ".cdb, .msh, .feb, .vtu, .mesh: see tet2fem)")
      .optional("switches",
                "TetGen switches as its program takes them, e.g. pq1.414 or -pq1.2a0.5V; p, z (and A "
                "with --regions) are added; other options append to them")
      .option("radius-edge", 1.414, "radius-edge ratio bound (TetGen q); applies unless --switches is given without it",
              core::cli::at_least(1.0))
      .optional("min-dihedral", "minimum dihedral angle bound in degrees (TetGen q RATIO/ANGLE)",
                core::cli::in_range(0, 70))
      .optional("max-volume", "maximum tet volume in mm^3 (TetGen a)", core::cli::at_least(0))
      .option("optimize", 2, "mesh optimization level (TetGen O; 0 = none); added only when given",
              core::cli::in_range(0, 9))
      .flag("regions",
            "a region attribute per enclosed shell (1, 2, ... by shell), as cell data in OUT.vtk; on a "
            "multi-material surface (per-face region and region2, as vol2surf --all-labels writes), "
            "attribute = label")
      .flag("fill-cavities", "mesh the inside of cavities too (no hole seeds), as TetGen does with a bare surface")
      .flag("repair",
            "repair the surface first, as surfrepair does with its defaults (merge duplicates, fill "
            "holes of up to 100 edges, remove self-intersections, orient shells)")
      .flag("no-check",
            "skip the surface check (holes, non-manifold edges, self-intersections) for a surface known "
            "to be clean, e.g. by surfcheck; TetGen then reports what it finds")
      .flag("no-retry",
            "fail when TetGen fails, instead of trying again with 'M', a tiny perturbation of the "
            "points (1e-6 of the bounding box), 'Y', then all three; and refuse a self-intersecting surface "
            "instead of repairing it where it intersects")
      .flag("no-vtk", "do not write OUT.vtk")
      .flag("ascii", "write OUT.vtk as ASCII instead of binary")
      .example("surf2tet spleen.ply -o spleen.1")
      .example("surf2tet spleen.ply -o spleen.1 --switches pq1.414V --json")
      .example("surf2tet two_tissues.ply -o tissues --regions --max-volume 2");
}

// What TetGen gets, and what the report says about how it was made.
struct Prepared {
  core::Plc plc;
  bool is_ply = false;
  std::optional<core::ShellNesting> nesting;       // when the seeds were computed from the shells
  std::vector<double> region_volumes;              // per region attribute k at k - 1, from the surface
  std::vector<core::MaterialPair> material_pairs;  // of a multi-material surface: its faces' labels by marker
  std::optional<core::MaterialCheck> material_check;
  std::size_t hole_seeds = 0;
  //! A triangle surface not checked (--no-check) and seeded here: kept, to be checked and repaired
  //! if TetGen finds it intersecting itself.
  std::optional<core::SurfaceMesh> unchecked_surface;
};

// A multi-material surface: checked by the materials' rules, one seed per
// material sheet.
void prepare_materials(const core::cli::Args& args, const std::string& name, core::SurfaceMesh surface,
                       Prepared& prepared) {
  if (args.flag("repair"))
    throw core::UsageError(
        "--repair does not handle multi-material surfaces "
        "(region and region2)");
  core::MaterialCheck check = core::check_materials(surface, 3);
  if (!check.is_consistent()) throw core::InputError(core::first_material_defect(check, surface), {name});
  if (!args.flag("no-check")) {
    core::SelfIntersectionOptions options;
    options.threads = args.threads();
    const auto pairs = core::find_self_intersections(surface, options);
    if (!pairs.empty())
      throw core::ProcessingError("surface intersects itself: " + std::to_string(pairs.size()) +
                                      " pairs of faces intersect: faces " + std::to_string(pairs[0][0]) + " and " +
                                      std::to_string(pairs[0][1]),
                                  {name});
  }
  core::MaterialPlcOptions options;
  options.fill_cavities = args.flag("fill-cavities");
  core::MaterialPlc plc = core::material_plc(surface, check, options, name);
  prepared.plc = std::move(plc.plc);
  prepared.hole_seeds = plc.hole_seeds;
  prepared.material_pairs = std::move(plc.pairs);
  prepared.material_check = std::move(check);
}

nlohmann::json repair_summary(const core::RepairReport& r) {
  return {{"merged_vertices", r.merged_vertices},
          {"removed_faces", r.repeated_vertex_faces + r.duplicate_faces + r.fin_faces},
          {"reversed_faces", r.reversed_faces},
          {"holes_filled", r.holes_filled},
          {"self_intersections_before", r.self_intersections_before},
          {"triangles_out", r.triangles_out}};
}

// The PLC's facets become the repaired triangles; its own seeds stay.
void replace_facets(core::Plc& plc, const core::SurfaceMesh& surface) {
  core::Plc repaired = core::surface_to_plc(surface, core::ShellNesting{}, {}).plc;
  plc.points = std::move(repaired.points);
  plc.facets = std::move(repaired.facets);
  plc.has_facet_markers = repaired.has_facet_markers;
  plc.point_marker.clear();
  plc.point_attributes.clear();
  plc.n_point_attributes = 0;
}

// A surface whose one defect is that it intersects itself (quadric decimation folds a thin part
// over; TetGen would refuse it) is repaired where it intersects: surfrepair's self-intersection
// removal, which takes out the faces around each cluster of intersecting pairs and refills the
// hole, and nothing else (no merging beyond exact duplicates, no hole filling). The repaired
// surface must then pass the whole check. Returns why it could not be repaired ("" when it was).
std::string repair_intersections(core::SurfaceMesh& surface, const std::string& name, const std::string& what,
                                 int threads, core::cli::Report& report) {
  core::RepairParams params;
  params.max_hole_edges = 0;
  params.float_coordinates = false;  // TetGen takes doubles
  params.threads = threads;
  core::SurfaceMesh repaired = surface;
  const core::RepairReport r = core::repair_surface(repaired, params);
  if (r.after.self_intersecting_pairs > 0)
    return "a local repair could not remove them (" + std::to_string(r.after.self_intersecting_pairs) + " pairs left)";
  try {
    core::require_meshable_surface(repaired, name, threads);
  } catch (const core::Error& error) {
    return std::string("the local repair left another defect: ") + error.what();
  }
  const std::size_t removed = r.pmp_removed_faces + r.refill_removed_faces + r.repeated_vertex_faces +
                              r.duplicate_faces + r.fin_faces + r.degenerate_faces;
  const std::size_t added = r.pmp_added_faces + r.refill_added_faces;
  report.add("self_intersection_repair", nlohmann::json{{"pairs_before", r.self_intersections_before},
                                                        {"removed_faces", removed},
                                                        {"added_faces", added},
                                                        {"rings", r.refill_rings},
                                                        {"triangles_in", r.triangles_in},
                                                        {"triangles_out", r.triangles_out},
                                                        {"handles_removed", r.refill_handles_removed}});
  core::log::warn(what + "; repaired there (" + std::to_string(removed) + " faces removed, " + std::to_string(added) +
                  " added) and meshed (" + name + ")");
  surface = std::move(repaired);
  return {};
}

// Hole and region seeds from the surface's shells: the PLC of a PLY, the seeds of a .poly/.smesh.
void seed(const core::cli::Args& args, const std::string& name, const core::SurfaceMesh& surface, Prepared& prepared) {
  prepared.nesting = core::nest_shells(surface, name);
  core::SurfacePlcOptions options;
  options.with_regions = args.flag("regions");
  options.fill_cavities = args.flag("fill-cavities");
  core::SurfacePlc seeded = core::surface_to_plc(surface, *prepared.nesting, options);
  prepared.region_volumes = std::move(seeded.region_volume);
  if (prepared.is_ply) {
    prepared.plc = std::move(seeded.plc);
  } else {
    prepared.plc.holes = std::move(seeded.plc.holes);
    prepared.plc.regions = std::move(seeded.plc.regions);
  }
}

// Reads the input; repairs, checks and seeds a triangle surface. A PLC file that brings its own
// holes or regions keeps them: it is meshed as TetGen would mesh it.
Prepared prepare(const core::cli::Args& args, const std::string& name, nlohmann::json& timing,
                 core::cli::Report& report) {
  const std::string& input = args.input();
  const std::string ext = input == "-" ? ".ply" : formats::extension_of(input);
  if (ext != ".ply" && ext != ".poly" && ext != ".smesh")
    throw core::InputError("unsupported input '" + ext + "': surf2tet reads .ply, .poly or .smesh", {name});
  Prepared prepared;
  prepared.is_ply = ext == ".ply";
  core::Plc& plc = prepared.plc;

  auto start = std::chrono::steady_clock::now();
  std::optional<core::SurfaceMesh> surface;
  if (prepared.is_ply) {
    surface = formats::read_surface(input);
  } else {
    plc = ext == ".poly" ? formats::read_poly(input) : formats::read_smesh(input);
    if (plc.facets.empty()) throw core::InputError("the PLC has no facets", {name});
    surface = core::plc_as_surface(plc);
    if (!surface) core::log::warn("surface check skipped: not every facet is a single triangle (" + name + ")");
  }
  timing["read"] = core::seconds_since(start);
  if (surface && prepared.is_ply && core::is_multi_material(*surface)) {
    start = std::chrono::steady_clock::now();
    prepare_materials(args, name, std::move(*surface), prepared);
    timing["check"] = core::seconds_since(start);
    return prepared;
  }
  if (!surface) {
    if (args.flag("repair")) throw core::UsageError("--repair needs a triangle surface");
    if (args.flag("regions") && plc.regions.empty())
      throw core::UsageError("--regions needs a triangle surface, or a PLC with its own regions");
    return prepared;
  }

  if (args.flag("repair")) {
    start = std::chrono::steady_clock::now();
    core::RepairParams repair;
    repair.float_coordinates = false;  // TetGen takes doubles: no need to round as a PLY would
    repair.threads = args.threads();
    report.add("repair", repair_summary(core::repair_surface(*surface, repair)));
    if (!prepared.is_ply) replace_facets(plc, *surface);
    timing["repair"] = core::seconds_since(start);
  }
  if (!args.flag("no-check")) {
    start = std::chrono::steady_clock::now();
    try {
      core::require_meshable_surface(*surface, name, args.threads());
    } catch (const core::ProcessingError& error) {  // it intersects itself: the other defects are InputErrors
      // --repair already ran the same removal on the whole surface: what it left stays.
      if (args.flag("no-retry") || args.flag("repair")) throw;
      if (const std::string why = repair_intersections(*surface, name, error.what(), args.threads(), report);
          !why.empty())
        throw core::ProcessingError(error.what() + ("; " + why), {name});
      if (!prepared.is_ply) replace_facets(plc, *surface);
    }
    timing["check"] = core::seconds_since(start);
  }

  const bool has_own_seeds = !prepared.is_ply && (!plc.holes.empty() || !plc.regions.empty());
  if (has_own_seeds) return prepared;
  start = std::chrono::steady_clock::now();
  seed(args, name, *surface, prepared);
  timing["shells"] = core::seconds_since(start);
  if (prepared.is_ply && args.flag("no-check")) prepared.unchecked_surface = std::move(surface);
  return prepared;
}

// TetGen's verdict on a surface surf2tet did not check: when it finds the surface intersecting
// itself, the check finds where, the repair mends it there, and the tries start again.
core::TetgenResult tetrahedralize_or_repair(const core::cli::Args& args, const std::string& name, Prepared& prepared,
                                            const core::TetgenParams& params, core::cli::Report& report) {
  try {
    return core::tetrahedralize(prepared.plc, params, name);
  } catch (const core::TetgenFailure& failure) {
    if (!prepared.unchecked_surface || !params.is_retried || !failure.found_self_intersection()) throw;
    core::SurfaceMesh& surface = *prepared.unchecked_surface;
    try {
      core::require_meshable_surface(surface, name, args.threads());  // another defect is its error
    } catch (const core::ProcessingError& intersections) {
      if (const std::string why = repair_intersections(surface, name, intersections.what(), args.threads(), report);
          !why.empty())
        throw core::ProcessingError(failure.what() + ("; " + std::string(intersections.what())) + "; " + why, {name});
      seed(args, name, surface, prepared);
      core::TetgenResult result = core::tetrahedralize(prepared.plc, params, name);
      result.failed_attempts.insert(result.failed_attempts.begin(), failure.attempts.begin(), failure.attempts.end());
      return result;
    }
    throw;  // the exact check finds no intersection: TetGen's failure stands
  }
}

core::TetgenParams tetgen_params(const core::cli::Args& args) {
  core::TetgenParams params;
  if (args.given("switches")) params.switches = args.get<std::string>("switches");
  // The default bound applies to meshes built from the named options, not to given switches.
  if (args.given("radius-edge") || !args.given("switches")) params.radius_edge = args.get<double>("radius-edge");
  if (args.given("min-dihedral")) params.min_dihedral = std::stod(args.get<std::string>("min-dihedral"));
  if (args.given("max-volume")) params.max_volume = std::stod(args.get<std::string>("max-volume"));
  if (args.given("optimize")) params.optimize = args.get<int>("optimize");
  params.with_regions = args.flag("regions");
  params.is_verbose = args.verbose();
  params.is_retried = !args.flag("no-retry");
  return params;
}

// OUT.node, OUT.ele, OUT.face and OUT.vtk for a TetGen basename, or the one file of the format -o
// names (a deck: OUT.inp ...); committed together, so a failure leaves none of them.
nlohmann::json write_outputs(const core::cli::Args& args, const core::TetMesh& mesh, const formats::MesherOutput& out,
                             bool is_ply) {
  core::io::OutputSet outputs;
  if (!out.is_tetgen) {
    nlohmann::json written = formats::write_tet_mesh(mesh, out.path, outputs, {false, args.provenance()});
    outputs.commit_all();
    return written;
  }
  const std::string& basename = out.basename;
  formats::TetgenWriteOptions tetgen;
  tetgen.provenance = args.provenance();
  tetgen.first_index = is_ply ? 0 : 1;  // as TetGen writes them: PLY indices are 0-based
  formats::write_tetgen_mesh(mesh, basename, outputs, tetgen);
  nlohmann::json written = {basename + ".node", basename + ".ele"};
  if (!mesh.faces.empty()) written.push_back(basename + ".face");
  if (!args.flag("no-vtk")) {
    formats::VtkWriteOptions vtk;
    vtk.is_binary = !args.flag("ascii");
    vtk.provenance = args.provenance();
    formats::write_vtk_tets(mesh, outputs.add(basename + ".vtk", vtk.is_binary).stream(), vtk);
    written.push_back(basename + ".vtk");
  }
  outputs.commit_all();
  return written;
}

// The tries TetGen failed before the one that made the mesh: in the report, and said on stderr,
// since the mesh is not what the switches alone would have made.
void report_retries(const core::TetgenResult& result, const std::string& name, core::cli::Report& report) {
  nlohmann::json attempts = nlohmann::json::array();
  for (const auto& a : result.failed_attempts)
    attempts.push_back(
        {{"switches", a.switches}, {"perturbation", a.perturbation}, {"failure", a.failure}, {"code", a.code}});
  attempts.push_back({{"switches", result.switches}, {"perturbation", result.perturbation}});
  report.add("tetgen_attempts", attempts);
  if (result.failed_attempts.empty()) return;
  std::string how = "switches " + result.switches;
  if (result.perturbation > 0)
    how += " and the points moved by up to " + core::cli::format_number(result.perturbation, 3) + " mm";
  core::log::warn("tetgen failed (" + result.failed_attempts[0].failure + "); meshed on try " +
                  std::to_string(result.failed_attempts.size() + 1) + " with " + how + " (" + name + ")");
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const std::string name = args.input() == "-" ? "stdin" : args.input();
  const formats::MesherOutput out = formats::mesher_output(args.output());
  nlohmann::json timing;
  Prepared prepared = prepare(args, name, timing, report);
  core::TetgenParams params = tetgen_params(args);
  // A multi-material mesh always has regions inside: they orient and check its faces.
  params.with_regions = params.with_regions || prepared.material_check.has_value();
  core::TetgenResult result = tetrahedralize_or_repair(args, name, prepared, params, report);
  timing["tetgen"] = result.seconds;
  report_retries(result, name, report);
  std::optional<core::MaterialFaces> material_faces;  // labels and orientation as vol2tet's
  if (prepared.material_check) {
    material_faces = core::material_faces(result.mesh, prepared.material_pairs);
    if (!args.flag("regions")) result.mesh.n_tet_attributes = 0, result.mesh.tet_attributes.clear();
  }
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json written = write_outputs(args, result.mesh, out, prepared.is_ply);
  timing["write"] = core::seconds_since(start);

  const auto regions = core::region_volumes(result.mesh);
  double volume = 0;
  for (const auto& r : regions) volume += r.volume;
  report.add("input", name);
  report.add("switches", result.switches);
  report.add("points_in", prepared.plc.points.size());
  report.add("facets_in", prepared.plc.facets.size());
  if (prepared.nesting) {
    report.add("shells", prepared.nesting->shells.size());
    report.add("cavities", prepared.nesting->cavity_count());
    report.add("enclosed_volume", prepared.nesting->enclosed_volume(args.flag("fill-cavities")));
  }
  report.add("points", result.mesh.n_points());
  report.add("tets", result.mesh.n_tets());
  report.add("faces", result.mesh.faces.size());
  report.add("steiner_points",
             static_cast<long long>(result.mesh.n_points()) - static_cast<long long>(prepared.plc.points.size()));
  if (result.steiner_inside >= 0)
    report.add("steiner", nlohmann::json{{"inside", result.steiner_inside},
                                         {"on_facets", result.steiner_on_facets},
                                         {"on_segments", result.steiner_on_segments}});
  report.add("volume", volume);
  if (result.mesh.has_region()) {
    nlohmann::json per_region = nlohmann::json::object();
    for (const auto& r : regions) {
      nlohmann::json j = {{"tets", r.tets}, {"volume", r.volume}};
      const auto k = static_cast<std::size_t>(r.attribute);
      if (r.attribute == static_cast<double>(k) && k >= 1 && k <= prepared.region_volumes.size())
        j["enclosed_volume"] = prepared.region_volumes[k - 1];
      if (prepared.material_check)
        if (const auto* m = prepared.material_check->find(static_cast<std::int32_t>(r.attribute));
            m && r.attribute == m->label)
          j["enclosed_volume"] = m->volume;
      per_region[core::cli::format_number(r.attribute, 17)] = j;
    }
    report.add("region_count", regions.size());
    report.add("regions", per_region);
  }
  if (material_faces) {
    report.add("materials", prepared.material_check->materials.size());
    report.add("hole_seeds", prepared.hole_seeds);
    report.add("junction_edges", prepared.material_check->junction_edges);
    report.add("interface_faces", material_faces->interface_faces);
    report.add("mismatched_faces", material_faces->mismatched_faces);
    report.add("unrecovered_faces", material_faces->unrecovered_faces);
    report.add("replacement_faces", material_faces->replacement_faces);
    if (material_faces->unrecovered_faces > 0) {
      nlohmann::json lost = nlohmann::json::array();
      for (const auto& m : material_faces->unrecovered)
        lost.push_back("face " + std::to_string(m.face) + " at " + core::position_text(m.centroid) +
                       " between labels " + std::to_string(m.pair[0]) + "|" + std::to_string(m.pair[1]));
      report.add("unrecovered_face_list", lost);
      core::log::warn("tetgen split " + std::to_string(material_faces->unrecovered_faces) +
                      " surface faces by points a little off them (first: " + lost.front().get<std::string>() +
                      "); their tets' " + std::to_string(material_faces->replacement_faces) +
                      " faces between the same labels are written instead (" + name + ")");
    }
    nlohmann::json listed = nlohmann::json::array();
    for (const auto& m : material_faces->mismatches) listed.push_back(core::mismatch_text(m));
    if (!listed.empty()) report.add("mismatched_face_list", listed);
    if (material_faces->mismatched_faces > 0)
      core::log::warn(std::to_string(material_faces->mismatched_faces) +
                      " faces are not shared by exactly the tets of the two materials they separate (" + name +
                      "): " + core::mismatch_text(material_faces->mismatches.front()));
  }
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& phase : result.phases) phases[phase.name] = phase.seconds;
  if (!result.phases.empty()) report.add("tetgen_phases", phases);
  report.add("timing", timing);
  report.add("peak_memory_bytes", std::max(core::peak_memory_bytes(), result.peak_memory_bytes));
  report.add("outputs", written);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
