// surfdecimate: reduce the triangles of a surface (the thesis' vtkDecimatePro step, and
// Garland-Heckbert quadric edge collapse), reporting the reduction reached, not only the one asked.

#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>
#include <string>

#include "formats/mesh_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/decimate.h"
#include "libcore/surface/hausdorff.h"
#include "libcore/surface/intersection_guard.h"
#include "libcore/surface/material_check.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("surfdecimate", "reduce the triangles of a surface")
      .input("input", "surface to decimate (.ply, '-' = stdin)")
      .output("decimated surface (.ply or .vtk, '-' = PLY on stdout)")
      .option("method", "quadric",
              "quadric (Garland-Heckbert edge collapse) or pro (vtkDecimatePro-style vertex removal)",
              core::cli::one_of({"quadric", "pro"}))
      .option("reduction", 0.0, "fraction of the triangles to remove, in [0, 1) (or --target-faces)")
      .option("target-faces", 0, "number of triangles to reach (or --reduction)", core::cli::at_least(1))
      .option("max-error", 0.0,
              "mm: refuse operations that would put the surface farther than this from the input (symmetric "
              "Hausdorff bound; default: unbounded)")
      .option("feature-angle", 15.0, "pro: degrees between face normals that make an edge a feature edge",
              core::cli::in_range(0.0, 180.0))
      .option("split-angle", 75.0, "pro without --preserve-topology: feature angle where the mesh may be split",
              core::cli::in_range(0.0, 180.0))
      .flag("preserve-topology", "keep genus and shells (pro: never split the mesh); fail if they change")
      .flag("keep-boundary-vertices", "pro: never remove a boundary vertex")
      .flag("measure", "report the symmetric Hausdorff distance between input and output")
      .flag("ascii", "write ASCII PLY or VTK instead of binary")
      .example("surfdecimate spleen.ply --reduction 0.6 --method pro --preserve-topology -o spleen_dec.ply")
      .example("surfdecimate brain.ply --target-faces 20000 --max-error 0.5 --measure -o brain_dec.ply");
}

nlohmann::json to_json(const core::SurfaceTopologySummary& t) {
  return {{"euler_characteristic", t.euler_characteristic},
          {"shells", t.shells},
          {"genus", t.genus},
          {"boundary_loops", t.boundary_loops},
          {"boundary_edges", t.boundary_edges},
          {"non_manifold_edges", t.non_manifold_edges}};
}

nlohmann::json to_json(const core::DistanceStats& d) { return {{"max", d.max}, {"mean", d.mean}, {"rms", d.rms}}; }

core::DecimateParams params_from(const core::cli::Args& args) {
  const bool has_reduction = args.given("reduction"), has_target = args.given("target-faces");
  if (has_reduction == has_target) throw core::UsageError("give either --reduction or --target-faces");
  core::DecimateParams params;
  params.method = core::decimate_method_from_string(args.get<std::string>("method"));
  if (params.method == core::DecimateMethod::quadric) {
    for (const char* option : {"feature-angle", "split-angle", "keep-boundary-vertices"}) {
      if (args.given(option)) throw core::UsageError(std::string("--") + option + " applies to --method pro only");
    }
  }
  if (has_reduction) {
    params.reduction = args.get<double>("reduction");
    if (!(params.reduction >= 0 && params.reduction < 1)) {
      throw core::UsageError("--reduction must be in [0, 1), got " + core::cli::format_number(params.reduction));
    }
  } else {
    params.target_faces = static_cast<std::size_t>(args.get<int>("target-faces"));
  }
  if (args.given("max-error")) {
    params.max_error = args.get<double>("max-error");
    if (!(params.max_error > 0) || !std::isfinite(params.max_error)) {
      throw core::UsageError("--max-error must be a positive length in mm, got " +
                             core::cli::format_number(params.max_error));
    }
  }
  params.feature_angle = args.get<double>("feature-angle");
  params.split_angle = args.get<double>("split-angle");
  params.preserve_topology = args.flag("preserve-topology");
  params.boundary_vertex_deletion = !args.flag("keep-boundary-vertices");
  return params;
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const core::DecimateParams params = params_from(args);
  const std::string& input = args.input();
  const std::string where = input == "-" ? "stdin" : input;
  core::SurfaceMesh mesh = formats::read_surface(input);
  if (mesh.triangles.empty()) throw core::InputError("surface has no triangles", {where});
  const core::SurfaceMesh original = args.flag("measure") ? mesh : core::SurfaceMesh{};

  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  core::DecimateResult result;
  // A multi-material surface: interfaces and junctions stay (their vertices are locked), and the
  // decimation is undone where it would make faces intersect.
  std::optional<core::MaterialCheck> materials_before;
  std::optional<core::IntersectionGuard> guard;
  if (core::is_multi_material(mesh)) materials_before = core::check_materials(mesh);
  try {
    if (materials_before)
      guard =
          core::decimate_without_intersections(mesh, params, result, args.threads(), 6, args.progress("decimating"));
    else
      result = core::decimate(mesh, params, args.progress("decimating"));
  } catch (const core::Error& e) {
    if (!e.where().path.empty() || e.code() == core::ExitCode::usage) throw;
    throw core::Error(e.code(), e.what(), {where});
  }
  const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
  // Decimation is serial: its CPU time is what benchmarks compare on a busy machine.
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  report.add("method", core::to_string(result.method));
  report.add("triangles_in", result.faces_in);
  report.add("triangles_out", result.faces_out);
  report.add("points_in", result.vertices_in);
  report.add("points_out", result.vertices_out);
  report.add("reduction_asked", result.reduction_asked);
  report.add("reduction_achieved", result.reduction_achieved);
  nlohmann::json parameters = {{"preserve_topology", params.preserve_topology}};
  if (params.target_faces > 0) parameters["target_faces"] = params.target_faces;
  if (std::isfinite(params.max_error)) parameters["max_error"] = params.max_error;
  if (params.method == core::DecimateMethod::pro) {
    parameters["feature_angle"] = params.feature_angle;
    if (!params.preserve_topology) parameters["split_angle"] = params.split_angle;
    parameters["boundary_vertex_deletion"] = params.boundary_vertex_deletion;
  }
  report.add("parameters", parameters);
  report.add("operations", result.operations);
  if (std::isfinite(params.max_error)) report.add("refused_by_max_error", result.refused_by_error);
  if (params.method == core::DecimateMethod::pro) report.add("vertex_splits", result.vertex_splits);
  if (params.method == core::DecimateMethod::pro && materials_before)
    report.add("junction_removals", result.junction_removals);
  report.add("topology_in", to_json(result.topology_in));
  report.add("topology_out", to_json(result.topology_out));
  if (materials_before) {
    report.add("materials", core::material_changes(*materials_before, core::check_materials(mesh)));
    report.add("intersections", core::to_json(*guard));
    if (guard->pairs_left > 0)
      core::log::warn(std::to_string(guard->pairs_left) + " intersecting pairs of faces are left (" + where + ")");
  }
  report.add("decimation_seconds", seconds.count());
  report.add("decimation_cpu_seconds", cpu_seconds);
  if (args.flag("measure")) {
    core::HausdorffOptions options;
    options.threads = args.threads();
    const core::HausdorffResult h = core::hausdorff(original, mesh, options, args.progress("measuring"));
    report.add("hausdorff", nlohmann::json{{"a_to_b", to_json(h.a_to_b)},
                                           {"b_to_a", to_json(h.b_to_a)},
                                           {"symmetric", to_json(h.symmetric)},
                                           {"bbox_diagonal", h.bbox_diagonal}});
  }
  formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
