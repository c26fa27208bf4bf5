// surfsmooth: smooth a triangle surface (the thesis' vtkSmoothPolyDataFilter step, and the
// non-shrinking Taubin, HC and windowed-sinc smoothers).

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/edge_length.h"
#include "libcore/surface/intersection_guard.h"
#include "libcore/surface/material_check.h"
#include "libcore/surface/smooth.h"
#include "libcore/surface/smooth_volumes.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("surfsmooth", "smooth a triangle surface")
      .input("input", "surface to smooth (.ply, '-' = stdin)")
      .output("smoothed surface (.ply or .vtk, '-' = PLY on stdout)")
      .option("method", "laplace",
              "laplace (vtkSmoothPolyDataFilter), taubin (lambda/mu), hc (Vollmer's HC-Laplacian) or sinc "
              "(vtkWindowedSincPolyDataFilter)",
              core::cli::one_of({"laplace", "taubin", "hc", "sinc"}))
      .option("iterations", 10, "smoothing steps (sinc: the filter's degree; its default is 20)",
              core::cli::at_least(1))
      .option("lambda", 0.01,
              "laplace: relaxation factor per step; taubin: its positive factor (default 0.33, Taubin 1995)",
              core::cli::in_range(0.0, 1.0))
      .option("mu", 0.0, "taubin: negative factor, below -lambda (0 = from --pass-band)")
      .option("pass-band", 0.1, "taubin: k_pb = 1/lambda + 1/mu, in (0, 1/lambda); sinc: pass band, in (0, 2)",
              core::cli::at_least(0.0))
      .option("window", "hamming",
              "sinc: window of the filter; hamming is VTK 9.1's (shrinks by about 0.5% in volume), nuttall VTK "
              "9.2's default (keeps the size)",
              core::cli::one_of({"hamming", "nuttall", "blackman", "hanning"}))
      .option("alpha", 0.1, "hc: weight of the original positions", core::cli::in_range(0.0, 1.0))
      .option("beta", 0.5, "hc: weight of a vertex's own correction", core::cli::in_range(0.0, 1.0))
      .option("convergence", 0.0,
              "laplace: stop when no vertex's offset to its neighbours' mean exceeds this fraction of the "
              "bounding-box diagonal (0 = run every iteration)",
              core::cli::at_least(0.0))
      .option("feature-angle", 60.0, "degrees between face normals that make an edge a feature edge",
              core::cli::in_range(0.0, 180.0))
      .option("edge-angle", 15.0, "degrees a feature or boundary line may turn at a vertex that slides along it",
              core::cli::in_range(0.0, 180.0))
      .flag("feature-edge-smoothing", "detect feature edges (--feature-angle); their vertices slide along them")
      .flag("boundary-smoothing", "let boundary vertices slide along the boundary (default: fixed)")
      .option("max-displacement", 0.0, "mm a vertex may move from its input position (0 = unbounded)",
              core::cli::at_least(0.0))
      .option("volumes", "",
              "multi-material: vol2surf's --json report of the surface's labels; after smoothing, each material "
              "is brought to its voxel volume there by one normal offset per material, interfaces kept shared")
      .flag("ascii", "write ASCII PLY or VTK instead of binary")
      .example("surfsmooth spleen.ply -o spleen_smooth.ply")
      .example("surfsmooth skull.ply --method taubin --iterations 50 -o skull_smooth.ply")
      .example("surfsmooth brain.ply --method sinc --pass-band 0.05 --max-displacement 0.5 -o brain_smooth.ply")
      .example("surfsmooth tissues.ply --volumes tissues.vol2surf.json -o tissues_smooth.ply");
}

// Each label's voxel volume from vol2surf's report (its "materials").
std::map<std::int32_t, double> voxel_volumes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError("cannot open the volumes report", {path});
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(std::string("not a JSON report: ") + e.what(), {path});
  }
  if (!report.is_object() || !report.contains("materials") || !report["materials"].is_array())
    throw core::InputError("no \"materials\" list: not a report of vol2surf --all-labels --json", {path});
  std::map<std::int32_t, double> volumes;
  for (const auto& m : report["materials"]) {
    if (!m.is_object() || !m.contains("label") || !m["label"].is_number_integer() || !m.contains("voxel_volume") ||
        !m["voxel_volume"].is_number())
      throw core::InputError("a material without an integer \"label\" and a \"voxel_volume\": " + m.dump(), {path});
    const double volume = m["voxel_volume"].get<double>();
    if (!(volume > 0))
      throw core::InputError("label " + std::to_string(m["label"].get<long long>()) + " has voxel volume " +
                                 m["voxel_volume"].dump() + ", not a positive number",
                             {path});
    volumes[m["label"].get<std::int32_t>()] = volume;
  }
  return volumes;
}

// Options that mean something for one method only: giving them to another is a mistake worth an error.
void check_method_options(const core::cli::Args& args, core::SmoothMethod method) {
  struct Owner {
    const char* option;
    std::vector<core::SmoothMethod> methods;
    const char* names;
  };
  using M = core::SmoothMethod;
  const Owner owners[] = {{"lambda", {M::laplace, M::taubin}, "laplace and taubin"},
                          {"mu", {M::taubin}, "taubin"},
                          {"pass-band", {M::taubin, M::sinc}, "taubin and sinc"},
                          {"window", {M::sinc}, "sinc"},
                          {"alpha", {M::hc}, "hc"},
                          {"beta", {M::hc}, "hc"},
                          {"convergence", {M::laplace}, "laplace"}};
  for (const Owner& owner : owners) {
    if (!args.given(owner.option)) continue;
    bool is_owned = false;
    for (M m : owner.methods) is_owned = is_owned || m == method;
    if (!is_owned)
      throw core::UsageError(std::string("--") + owner.option + " applies to --method " + owner.names + " only");
  }
  if (args.given("mu") && args.given("pass-band")) throw core::UsageError("give --mu or --pass-band, not both");
}

// Per material: its volume before, the target, after the offsets and at the end (after the
// intersection guard, which may put vertices back), and its offset.
nlohmann::json restored_report(const core::VolumeRestoreResult& r, const core::MaterialCheck& final_check) {
  nlohmann::json materials = nlohmann::json::array();
  std::string missed;
  for (const auto& m : r.materials) {
    const core::MaterialSummary* now = final_check.find(m.label);
    const double final_volume = now ? now->volume : 0.0;
    materials.push_back({{"label", m.label},
                         {"volume_before", m.before},
                         {"target", m.target},
                         {"volume_offset", m.after},
                         {"volume_after", final_volume},
                         {"offset", m.offset},
                         {"error_percent", 100.0 * (final_volume / m.target - 1)}});
    if (std::abs(final_volume / m.target - 1) > 1e-3)
      missed += (missed.empty() ? "" : ", ") + std::to_string(m.label) + " (" +
                core::cli::format_number(100.0 * (final_volume / m.target - 1), 3) + "%)";
  }
  if (!missed.empty())
    core::log::warn("volumes restored but for labels " + missed +
                    (r.is_capped ? ": an offset reached half the mean edge length" : ": intersections were undone"));
  return {
      {"steps", r.steps}, {"max_displacement", r.max_displacement}, {"capped", r.is_capped}, {"materials", materials}};
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const core::SmoothMethod method = core::smooth_method_from_string(args.get<std::string>("method"));
  check_method_options(args, method);

  core::SmoothParams params;
  params.method = method;
  params.iterations = args.given("iterations") || method != core::SmoothMethod::sinc ? args.get<int>("iterations") : 20;
  params.lambda = args.given("lambda") || method != core::SmoothMethod::taubin ? args.get<double>("lambda") : 0.33;
  params.mu = args.get<double>("mu");
  params.pass_band = args.get<double>("pass-band");
  params.window = core::sinc_window_from_string(args.get<std::string>("window"));
  params.alpha = args.get<double>("alpha");
  params.beta = args.get<double>("beta");
  params.convergence = args.get<double>("convergence");
  params.stencil.feature_edge_smoothing = args.flag("feature-edge-smoothing");
  params.stencil.feature_angle = args.get<double>("feature-angle");
  params.stencil.boundary_smoothing = args.flag("boundary-smoothing");
  params.stencil.edge_angle = args.get<double>("edge-angle");
  params.max_displacement = args.get<double>("max-displacement");
  params.threads = args.threads();
  core::check_smooth_params(params);

  const std::string& input = args.input();
  core::SurfaceMesh mesh = formats::read_surface(input);
  if (mesh.triangles.empty()) throw core::InputError("surface has no triangles", {input == "-" ? "stdin" : input});
  std::optional<std::map<std::int32_t, double>> target_volumes;
  if (args.given("volumes")) {
    if (!core::is_multi_material(mesh))
      throw core::UsageError("--volumes applies to a multi-material surface (vol2surf --all-labels) only");
    target_volumes = voxel_volumes(args.get<std::string>("volumes"));
  }

  // Wall and processor time of the smoothing alone (CPU time, of all threads, says more than wall time
  // when other work shares the cores).
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  // A multi-material surface: junction curves slide along themselves (non-manifold edges are
  // feature edges), their ends stay; no face may come to intersect another.
  std::optional<core::MaterialCheck> materials_before;
  std::vector<core::Vec3> points_before;
  if (core::is_multi_material(mesh)) materials_before = core::check_materials(mesh), points_before = mesh.points;
  const core::SmoothResult result = core::smooth(mesh, params, args.progress("smoothing"));
  // The offsets stay below half an edge: beyond, faces would fold over their neighbours.
  std::optional<core::VolumeRestoreResult> restored;
  if (target_volumes)
    restored = core::restore_material_volumes(mesh, *target_volumes, 0.5 * core::mean_edge_length(mesh),
                                              materials_before->is_junction_corner);
  std::optional<core::IntersectionGuard> guard;
  if (materials_before) guard = core::restore_intersecting(mesh, points_before, params.threads);
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const std::chrono::duration<double> smoothing = std::chrono::steady_clock::now() - start;
  formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});

  report.add("points", mesh.n_vertices());
  report.add("triangles", mesh.n_triangles());
  report.add("method", core::to_string(method));
  nlohmann::json parameters = {{"iterations", params.iterations}};
  switch (method) {
    case core::SmoothMethod::laplace:
      parameters["lambda"] = params.lambda;
      parameters["convergence"] = params.convergence;
      break;
    case core::SmoothMethod::taubin:
      parameters["lambda"] = params.lambda;
      parameters["mu"] = result.mu;
      parameters["pass_band"] = 1 / params.lambda + 1 / result.mu;
      break;
    case core::SmoothMethod::hc:
      parameters["alpha"] = params.alpha;
      parameters["beta"] = params.beta;
      break;
    case core::SmoothMethod::sinc:
      parameters["pass_band"] = params.pass_band;
      parameters["window"] = core::to_string(params.window);
      parameters["gain_at_zero"] = result.sinc_gain_at_zero;
      break;
  }
  parameters["feature_edge_smoothing"] = params.stencil.feature_edge_smoothing;
  parameters["feature_angle"] = params.stencil.feature_angle;
  parameters["boundary_smoothing"] = params.stencil.boundary_smoothing;
  parameters["edge_angle"] = params.stencil.edge_angle;
  parameters["max_displacement"] = params.max_displacement;
  report.add("parameters", parameters);
  report.add("iterations", result.iterations);
  report.add("vertices", nlohmann::json{{"simple", result.simple},
                                        {"feature_edge", result.feature_edge},
                                        {"boundary_edge", result.boundary_edge},
                                        {"fixed", result.fixed},
                                        {"isolated", result.isolated}});
  nlohmann::json volume = {{"closed", result.is_closed}};
  if (result.is_closed) {
    volume["before"] = result.volume_before;
    volume["after"] = result.volume_after;
    volume["change_percent"] =
        result.volume_before != 0 ? 100.0 * (result.volume_after - result.volume_before) / result.volume_before : 0.0;
    volume["collapsed_shells"] = result.collapsed_shells;
  }
  report.add("volume", volume);
  if (result.collapsed_shells > 0)
    core::log::warn(
        std::to_string(result.collapsed_shells) + " closed shell" + (result.collapsed_shells == 1 ? "" : "s") +
        " collapsed or turned inside out: islands of a few voxels, which volseg --min-component removes first");
  report.add("displacement",
             nlohmann::json{
                 {"max", result.max_displacement}, {"mean", result.mean_displacement}, {"clamped", result.clamped}});
  if (materials_before) {
    const core::MaterialCheck materials_after = core::check_materials(mesh);
    report.add("materials", core::material_changes(*materials_before, materials_after));
    report.add("intersections", core::to_json(*guard));
    if (restored) report.add("volumes_restored", restored_report(*restored, materials_after));
  }
  report.add("seconds_smoothing", smoothing.count());
  report.add("cpu_seconds_smoothing", cpu_seconds);
  report.add("output", args.output());
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
