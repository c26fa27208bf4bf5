// hausdorff: Metro's distance between two surfaces (the thesis' surface error measure, eqs. 4.3-4.7),
// max, area-weighted mean and RMS in both directions and symmetric.

#include "libcore/surface/hausdorff.h"

#include <cstdint>
#include <string>

#include "formats/mesh_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("hausdorff", "distance between two surfaces (Metro: max, mean, RMS, both directions)")
      // One variadic positional checked for two values: two .input() positionals trip CLI11 2.1.2
      // ("a: At Most 1 required but received 2").
      .inputs("surfaces", "A.ply B.ply: the two surfaces (one of them may be '-' = stdin)")
      .option("samples", 0, "samples per surface (0 = max(100000, 10 x its faces))", core::cli::at_least(0))
      .option("seed", 1, "random seed of the face samples (same seed, same result)", core::cli::at_least(0))
      .optional("per-vertex", "write A with each vertex's distance to B as vertex property `quality` (.ply)")
      .example("hausdorff spleen_mc.ply spleen_smooth.ply")
      .example("hausdorff spleen_mc.ply spleen_decimated.ply --json --samples 1000000")
      .example("hausdorff a.ply b.ply --per-vertex a_error.ply");
}

core::SurfaceMesh read(const std::string& path) {
  core::SurfaceMesh mesh = formats::read_surface(path);
  if (mesh.triangles.empty()) throw core::InputError("surface has no triangles", {path == "-" ? "stdin" : path});
  return mesh;
}

nlohmann::json to_json(const core::DistanceStats& s) {
  return {{"max", s.max}, {"mean", s.mean}, {"rms", s.rms}, {"max_at", {s.max_at.x, s.max_at.y, s.max_at.z}}};
}

std::string text_line(const std::string& label, const core::DistanceStats& s) {
  using core::cli::format_number;
  return label + "max " + format_number(s.max) + "  mean " + format_number(s.mean) + "  rms " + format_number(s.rms) +
         " mm  (max at " + format_number(s.max_at.x) + " " + format_number(s.max_at.y) + " " +
         format_number(s.max_at.z) + ")\n";
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  if (args.inputs().size() != 2)
    throw core::UsageError("expected two surfaces A.ply B.ply, got " + std::to_string(args.inputs().size()));
  const std::string& path_a = args.inputs()[0];
  const std::string& path_b = args.inputs()[1];
  if (path_a == "-" && path_b == "-") throw core::UsageError("only one input can be stdin");
  const bool wants_per_vertex = args.given("per-vertex");
  const std::string per_vertex = wants_per_vertex ? args.get<std::string>("per-vertex") : std::string();
  if (wants_per_vertex && (per_vertex.empty() || per_vertex == "-"))
    throw core::UsageError("--per-vertex needs a file name (stdout carries the report)");
  if (wants_per_vertex && formats::extension_of(per_vertex) != ".ply")
    throw core::UsageError("--per-vertex writes .ply, not '" + per_vertex + "'");

  core::SurfaceMesh a = read(path_a);
  const core::SurfaceMesh b = read(path_b);
  core::HausdorffOptions options;
  options.samples = static_cast<std::size_t>(args.get<int>("samples"));
  options.seed = static_cast<std::uint64_t>(args.get<int>("seed"));
  options.threads = args.threads();
  options.with_per_vertex = wants_per_vertex;
  options.name_a = path_a == "-" ? "stdin" : path_a;
  options.name_b = path_b == "-" ? "stdin" : path_b;
  core::HausdorffResult result = core::hausdorff(a, b, options, args.progress("measuring"));

  if (wants_per_vertex) {
    a.quality = std::move(result.per_vertex_a);
    formats::write_surface(a, per_vertex, {false, args.provenance()});
  }

  report.add("samples", nlohmann::json{{"a", result.samples_a}, {"b", result.samples_b}});
  report.add("a_to_b", to_json(result.a_to_b));
  report.add("b_to_a", to_json(result.b_to_a));
  report.add("symmetric", to_json(result.symmetric));
  report.add("bbox_diagonal", result.bbox_diagonal);
  report.add("vertices",
             nlohmann::json{{"a_to_b_max", result.vertex_max_a_to_b}, {"b_to_a_max", result.vertex_max_b_to_a}});
  report.add("area", nlohmann::json{{"a", result.area_a}, {"b", result.area_b}});
  report.add("seed", options.seed);
  if (wants_per_vertex) report.add("per_vertex", per_vertex);

  using core::cli::format_number;
  std::string text = "A: " + path_a + " (" + std::to_string(result.samples_a) + " samples)\n" + "B: " + path_b + " (" +
                     std::to_string(result.samples_b) + " samples)\n";
  text += text_line("A -> B     ", result.a_to_b);
  text += text_line("B -> A     ", result.b_to_a);
  text += text_line("symmetric  ", result.symmetric);
  text += "bbox diagonal " + format_number(result.bbox_diagonal) +
          " mm (max = " + format_number(100.0 * result.symmetric.max / result.bbox_diagonal, 3) + "% of it)\n";
  report.set_text(text);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
