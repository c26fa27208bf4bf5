// vol2surf: the isosurface of a grey level or of one label of a volume, as a triangle surface in
// millimetres (the thesis' vtkContourFilter step): marching cubes as VTK's, watertight and manifold,
// or OpenVDB's adaptive mesher; or one surface of several labels with their shared interfaces.

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "formats/vdb.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/marching_cubes.h"
#include "libcore/surface/material_check.h"
#include "libcore/surface/multi_label_surface.h"
#include "libcore/surface/surface_volume.h"
#include "libcore/surface/topology.h"
#include "libcore/surface/vdb_mesher.h"
#include "libcore/util/seconds_since.h"
#include "libcore/volume/volume.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("vol2surf", "isosurface of a grey level or of one label of a volume")
      .input("input", "volume (.vdb, '-' = stdin)")
      .output("surface (.ply, or .vtk polydata; '-' = binary PLY on stdout)")
      .optional("iso", "iso value: inside is value >= iso (default: 127.5 for a 0..255 mask, i.e. an image with "
                       "values in 0..255 reaching above 127.5; with --label, 0.5 of the label's 0/1 indicator; "
                       "required for other images)")
      .optional("label", "surface of this label (value == label); default for a labels volume with one label")
      .flag("all-labels", "one surface of every label: each interface once, with per-face region/region2 = the "
                          "labels on its two sides (region the larger, 0 = outside), oriented from region to region2")
      .optional("labels", "as --all-labels for these labels only, e.g. 2,4,5 or 1-15 (others count as outside)")
      .option("method", "mc", "mc: marching cubes (VTK's vertices and triangles, watertight); vdb: OpenVDB's mesher",
              core::cli::one_of({"mc", "vdb"}))
      .option("adaptivity", 0.0, "--method vdb: 0 uniform .. 1 fewest triangles on flat parts", core::cli::in_range(0.0, 1.0))
      .flag("pad", "surround the volume by one outside voxel, closing the surface where it meets the border")
      .flag("ascii", "write ASCII PLY instead of binary")
      .example("vol2surf frog.vdb --label 14 -o spleen.ply")
      .example("vol2surf mask.vdb -o tissue.ply --pad")
      .example("vol2surf ct.vdb --iso 300 --method vdb --adaptivity 0.5 -o bone.ply --json")
      .example("vol2surf frog.vdb --labels 1-15 -o tissues.ply");
}

double parse_number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw core::UsageError("--" + option + " wants a number, got '" + text + "'");
  return value;
}

int parse_label(const std::string& text) {
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < INT32_MIN || value > INT32_MAX)
    throw core::UsageError("--label wants a whole number, got '" + text + "'");
  if (value == 0) throw core::UsageError("--label 0 is the background, not a label");
  return static_cast<int>(value);
}

std::string labels_text(const core::Volume& volume) {
  std::string text;
  for (const auto& [label, count] : volume.label_counts()) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text.empty() ? "none" : text;
}

// What the user asked for, with the defaults of --help filled in.
core::IsoSurfaceParams iso_params(const core::cli::Args& args, const core::Volume& volume, const std::string& input) {
  core::IsoSurfaceParams params;
  params.pad = args.flag("pad");
  params.threads = args.threads();
  const bool has_iso = args.given("iso");
  if (has_iso) params.iso = parse_number("iso", args.get<std::string>("iso"));
  if (args.given("label")) {
    params.label = parse_label(args.get<std::string>("label"));
    if (!has_iso) params.iso = 0.5;
    return params;
  }
  if (has_iso) return params;
  if (volume.kind() == core::VolumeKind::labels) {
    const auto counts = volume.label_counts();
    if (counts.empty()) throw core::InputError("labels volume holds no label (every voxel is 0)", {input});
    if (counts.size() != 1)
      throw core::UsageError("a labels volume needs --label (labels present: " + labels_text(volume) + ")", {input});
    params.label = counts.begin()->first;
    params.iso = 0.5;
    return params;
  }
  const core::ValueRange range = volume.value_range();
  if (range.min >= 0 && range.max <= 255 && range.max > 127.5) {
    params.iso = 127.5;  // a 0/255 mask (volseg), perhaps blurred: half way, as in the thesis
    return params;
  }
  throw core::UsageError("an image needs --iso (value range " + core::cli::format_number(range.min) + " .. " +
                             core::cli::format_number(range.max) + ")",
                         {input});
}

// "2,4,5" or "1-15" (or both, "1-3,7") as labels.
std::vector<std::int32_t> parse_label_list(const std::string& text) {
  std::vector<std::int32_t> labels;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-', 1);
    const int first = parse_label(dash == std::string::npos ? item : item.substr(0, dash));
    const int last = dash == std::string::npos ? first : parse_label(item.substr(dash + 1));
    if (last < first || last - first > 100000) throw core::UsageError("--labels: bad range '" + item + "'");
    for (int label = first; label <= last; ++label) labels.push_back(label);
    start = comma + 1;
  }
  return labels;
}

// --all-labels / --labels: one surface with shared interfaces, and its
// materials.
void run_multi(const core::cli::Args& args, core::cli::Report& report) {
  for (const char* option : {"iso", "label", "adaptivity"})
    if (args.given(option))
      throw core::UsageError(std::string("--") + option + " does not apply to --all-labels/--labels");
  if (args.flag("pad"))
    throw core::UsageError(
        "--pad does not apply to --all-labels/--labels "
        "(their surface is always closed)");
  if (args.flag("all-labels") && args.given("labels"))
    throw core::UsageError("give --all-labels or --labels, not both");
  if (args.get<std::string>("method") != "mc")
    throw core::UsageError("--all-labels/--labels use marching cubes (--method mc)");
  const std::string& input = args.input();
  const std::string where = input == "-" ? "stdin" : input;
  core::MultiLabelParams params;
  if (args.given("labels")) params.labels = parse_label_list(args.get<std::string>("labels"));

  const auto start = std::chrono::steady_clock::now();
  const core::Volume volume = formats::read_vdb(input);
  const double seconds_read = core::seconds_since(start);
  const auto meshing = std::chrono::steady_clock::now();
  core::MultiLabelStats stats;
  core::SurfaceMesh mesh;
  try {
    mesh = core::multi_label_surface(volume, params, &stats);
  } catch (const core::InputError& e) {
    if (!e.where().path.empty()) throw;
    throw core::InputError(e.what(), {where});
  }
  if (mesh.triangles.empty()) throw core::InputError("the surface is empty", {where});
  const double seconds_mesh = core::seconds_since(meshing);
  const core::MaterialCheck check = core::check_materials(mesh);
  const auto writing = std::chrono::steady_clock::now();
  formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});
  const double seconds_write = core::seconds_since(writing);
  if (!check.is_consistent()) core::log::warn("the materials' boundaries are not consistent: " + check.summary());

  nlohmann::json materials = nlohmann::json::array();
  using core::cli::format_number;
  std::string table;
  // Each material's volume as its voxels give it: what surfsmooth --volumes restores.
  const auto& spacing = volume.geometry().spacing;
  const double voxel = spacing[0] * spacing[1] * spacing[2];
  const auto counts = volume.label_counts();
  for (const core::MaterialSummary& m : check.materials) {
    const auto count = counts.find(m.label);
    materials.push_back({{"label", m.label},
                         {"triangles", m.triangles},
                         {"pieces", m.pieces},
                         {"enclosed_volume", m.volume},
                         {"voxel_volume", count == counts.end() ? 0.0 : voxel * static_cast<double>(count->second)}});
    table += "  " + std::to_string(m.label) + ": " + std::to_string(m.triangles) + " triangles, " +
             std::to_string(m.pieces) + " pieces, " + format_number(m.volume, 8) + " mm^3\n";
  }
  report.add("input", input);
  report.add("output", args.output());
  report.add("method", "mc");
  report.add("labels", stats.labels);
  report.add("triangles", mesh.n_triangles());
  report.add("vertices", mesh.n_vertices());
  report.add("interface_triangles", check.interface_triangles);
  report.add("outer_triangles", check.outer_triangles);
  report.add("junction_edges", check.junction_edges);
  report.add("junction_corners", check.junction_corners);
  report.add("closed", check.is_consistent());
  report.add("open_edges", check.open_edges);
  report.add("mismatched_edges", check.mismatched_edges);
  report.add("two_label_cubes", stats.two_label_cubes);
  report.add("junction_cubes", stats.junction_cubes);
  report.add("materials", materials);
  report.add("seconds_read", seconds_read);
  report.add("seconds_mesh", seconds_mesh);
  report.add("seconds_write", seconds_write);
  report.set_text(where + " -> " + args.output() + "\nlabels: " + std::to_string(stats.labels.size()) +
                  ", triangles: " + std::to_string(mesh.n_triangles()) + " (" +
                  std::to_string(check.interface_triangles) + " between labels), vertices: " +
                  std::to_string(mesh.n_vertices()) + "\njunction edges: " + std::to_string(check.junction_edges) +
                  ", junction corners: " + std::to_string(check.junction_corners) + ", " +
                  (check.is_consistent() ? "every boundary closed" : check.summary()) + "\nmaterials:\n" + table +
                  "time: read " + format_number(seconds_read, 3) + " s, mesh " + format_number(seconds_mesh, 3) +
                  " s, write " + format_number(seconds_write, 3) + " s\n");
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  if (args.flag("all-labels") || args.given("labels")) return run_multi(args, report);
  const std::string& input = args.input();
  const std::string where = input == "-" ? "stdin" : input;
  const std::string method = args.get<std::string>("method");
  if (method == "mc" && args.given("adaptivity")) throw core::UsageError("--adaptivity applies to --method vdb");

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const core::Volume volume = formats::read_vdb(input);
  const auto read = clock::now();
  const core::IsoSurfaceParams params = iso_params(args, volume, where);

  core::SurfaceMesh mesh;
  core::MarchingCubesStats stats;
  try {
    if (method == "mc") {
      mesh = core::marching_cubes(volume, params, &stats, args.progress("marching cubes"));
    } else {
      core::VdbMesherParams mesher;
      mesher.adaptivity = args.get<double>("adaptivity");
      mesh = core::vdb_isosurface(volume, params, mesher);
    }
  } catch (const core::InputError& e) {
    if (!e.where().path.empty()) throw;
    throw core::InputError(e.what(), {where});
  }
  if (mesh.triangles.empty())
    throw core::InputError(std::string("the isosurface is empty") +
                               (params.pad ? "" : " (a volume one voxel thick has no cubes: try --pad)"),
                           {where});
  const auto meshed = clock::now();

  const core::SurfaceTopology topology(mesh);
  const core::Shells shells = core::face_shells(topology);
  const auto per_shell = core::shell_topology(topology, shells);
  std::size_t boundary_edges = 0, non_manifold_edges = 0, non_manifold_vertices = 0;
  long genus = 0;
  for (const auto& shell : per_shell) {
    boundary_edges += shell.boundary_edges;
    non_manifold_edges += shell.non_manifold_edges;
    non_manifold_vertices += shell.non_manifold_vertices;
    genus = (genus < 0 || shell.genus < 0) ? -1 : genus + shell.genus;
  }
  const bool is_closed = boundary_edges == 0 && non_manifold_edges == 0;
  const double volume_mm3 = core::enclosed_volume(mesh);

  formats::write_surface(mesh, args.output(), {args.flag("ascii"), args.provenance()});
  const auto written = clock::now();

  if (boundary_edges > 0)
    core::log::warn("the surface is open: " + std::to_string(boundary_edges) +
                    " boundary edges where it meets the volume border (--pad closes it)");
  if (non_manifold_edges > 0 || non_manifold_vertices > 0)
    core::log::warn("the surface is not manifold: " + std::to_string(non_manifold_edges) + " edges with more than two triangles, " +
                    std::to_string(non_manifold_vertices) + " pinched vertices");
  if (stats.kept_degenerate_triangles > 0)
    core::log::warn(std::to_string(stats.kept_degenerate_triangles) +
                    " zero-area triangles kept where voxels hold exactly the iso value (merging them would break the surface)");

  const auto seconds = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  report.add("input", input);
  report.add("output", args.output());
  report.add("method", method);
  report.add("iso", params.iso);
  report.add("label", params.label ? nlohmann::json(*params.label) : nlohmann::json(nullptr));
  report.add("pad", params.pad);
  if (method == "vdb") report.add("adaptivity", args.get<double>("adaptivity"));
  report.add("triangles", mesh.n_triangles());
  report.add("vertices", mesh.n_vertices());
  report.add("euler_characteristic", core::euler_characteristic(topology));
  report.add("genus", genus);
  report.add("shells", shells.count);
  report.add("closed", is_closed);
  report.add("boundary_edges", boundary_edges);
  report.add("non_manifold_edges", non_manifold_edges);
  report.add("non_manifold_vertices", non_manifold_vertices);
  report.add("enclosed_volume", volume_mm3);
  if (method == "mc") {
    report.add("merged_vertices", stats.merged_vertices);
    report.add("removed_triangles", stats.removed_triangles);
    report.add("split_points", stats.split_points);
    report.add("kept_degenerate_triangles", stats.kept_degenerate_triangles);
    report.add("domain", nlohmann::json{{"lo", stats.domain.first}, {"hi", stats.domain.last}});
  }
  report.add("threads", params.threads);
  report.add("seconds_read", seconds(start, read));
  report.add("seconds_mesh", seconds(read, meshed));
  report.add("seconds_write", seconds(meshed, written));

  using core::cli::format_number;
  std::string text;
  text += where + " -> " + args.output() + "\n";
  text += "method: " + method + (method == "vdb" ? " (adaptivity " + format_number(args.get<double>("adaptivity")) + ")" : "") +
          ", iso " + format_number(params.iso) + (params.label ? " of label " + std::to_string(*params.label) : "") +
          (params.pad ? ", padded" : "") + "\n";
  text += "triangles: " + std::to_string(mesh.n_triangles()) + ", vertices: " + std::to_string(mesh.n_vertices()) + "\n";
  text += "shells: " + std::to_string(shells.count) + ", euler characteristic: " + std::to_string(core::euler_characteristic(topology)) +
          ", genus: " + (genus < 0 ? std::string("undefined") : std::to_string(genus)) + ", " +
          (is_closed ? "closed" : "open (" + std::to_string(boundary_edges) + " boundary edges)") + "\n";
  text += "enclosed volume: " + format_number(volume_mm3, 8) + " mm^3\n";
  text += "time: read " + format_number(seconds(start, read), 3) + " s, mesh " + format_number(seconds(read, meshed), 3) +
          " s, write " + format_number(seconds(meshed, written), 3) + " s\n";
  report.set_text(text);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
