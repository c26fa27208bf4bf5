// meshview: volumes, surfaces and tet meshes in one self-contained HTML page
// (2-D slices, 3-D, a clip plane coloured by quality or by any field), or a PNG
// of it through headless Chromium.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "formats/mesh_io.h"
#include "formats/meshview_page.h"
#include "formats/volume_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/view/headless_browser.h"
#include "libcore/view/view_scene.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("meshview", "volumes, surfaces and tet meshes in one HTML page, or a PNG of it")
      .inputs("inputs",
              "volumes (any dcm2vol input or .vdb), surfaces (.ply) and "
              "tet meshes (TetGen X.1 or X.1.ele, .vtk, .vtu)")
      .optional_output("the page (.html); may be omitted with --png")
      .optional("png", "also render a picture (.png) through headless Chromium")
      .optional("view",
                "what is shown first: 3d (default with a mesh), axial (default otherwise), coronal, sagittal, or "
                "3d+axial, 3d+coronal, 3d+sagittal (side by side)",
                core::cli::one_of({"3d", "axial", "coronal", "sagittal", "3d+axial", "3d+coronal", "3d+sagittal"}))
      .optional("slice",
                "slice index along the view's voxel axis (default: through the meshes' centre, else the middle)")
      .optional("clip",
                "clip plane: x, y or z, or NX,NY,NZ, optionally "
                "@POSITION in mm (default: the centre)")
      .optional("colour",
                "colour of the clipped tets: region, min_dihedral, max_dihedral, alpha, volume or a cell or point "
                "array (a vector's name: its magnitude; NAME x|y|z: a component); point data colours the surface too")
      .optional("worst",
                "show only the tets whose minimum dihedral angle "
                "is below this (degrees)")
      .optional("hide", "labels hidden at first, comma-separated")
      .list("names", "label names, L=NAME (repeatable, or comma-separated)")
      .flag("per-input",
            "each mesh or surface one region (labels 1, 2 ... named after the tissue), whatever its labels")
      .option("title", "", "page title (default: the first input's name)")
      .option("size", "1200x900", "picture size WxH in pixels (--png)")
      .option("compact-above", 1000000,
              "tets above which measures are 16-bit and interior tets "
              "decoded on demand",
              core::cli::at_least(0))
      .option("browser", "/usr/bin/chromium", "Chromium for --png (MEDMESH_CHROMIUM overrides the default)")
      .example("meshview frog.vdb frog.1 -o frog.html")
      .example(
          "meshview brain.vdb brain.1.ele --png brain.png --view "
          "axial --slice 40")
      .example(
          "meshview liver.1 --clip z --colour min_dihedral --png "
          "liver_clip.png");
}

enum class InputKind { volume, surface, tet_mesh };

InputKind kind_of(const std::string& path) {
  const std::string ext = formats::extension_of(path);
  if (ext == ".ply") return InputKind::surface;
  if (formats::is_tet_mesh_path(path)) return InputKind::tet_mesh;
  if (std::filesystem::exists(path + ".ele")) return InputKind::tet_mesh;  // a TetGen basename
  return InputKind::volume;
}

// The cell arrays (but the region) and the point data of a VTK mesh, as the page's fields.
std::vector<core::MeshField> mesh_fields(const std::vector<formats::CellField>& cells, const core::TetMesh& mesh) {
  std::vector<core::MeshField> fields;
  for (const auto& c : cells)
    if (c.name != "region") fields.push_back({c.name, false, 1, c.values});
  for (const core::PointField& p : mesh.point_fields) fields.push_back({p.name, true, p.components, p.values});
  return fields;
}

// A name for an input: its file stem, or its folder's name for the generic "mesh" of medmesh.mk's
// tissue folders (phantom/liver/mesh -> liver).
std::string tissue_name(const std::string& path) {
  const std::filesystem::path p(path);
  std::string stem = p.filename().string();
  stem = stem.substr(0, stem.find('.'));
  if ((stem == "mesh" || stem.empty()) && p.has_parent_path()) return p.parent_path().filename().string();
  return stem;
}

void name_labels(const core::cli::Args& args, core::ViewScene& scene) {
  const std::regex pair(R"(^\s*(-?\d+)\s*=\s*(.+?)\s*$)");
  for (const std::string& entry : args.list("names")) {
    std::size_t start = 0;
    while (start <= entry.size()) {
      const std::size_t comma = entry.find(',', start);
      const std::string item = entry.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      std::smatch m;
      if (!std::regex_match(item, m, pair)) throw core::UsageError("--names: expected L=NAME, got '" + item + "'");
      scene.name_label(std::stoi(m[1]), m[2]);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
}

nlohmann::json initial_state(const core::cli::Args& args, bool has_volume, bool has_3d) {
  nlohmann::json initial = nlohmann::json::object();
  if (args.given("view")) {
    const std::string view = args.get<std::string>("view");
    if (view.rfind("3d", 0) == 0 && !has_3d)
      throw core::UsageError("--view " + view + " needs a surface or a tet mesh");
    if (view != "3d" && !has_volume) throw core::UsageError("--view " + view + " needs a volume");
    initial["view"] = view;
  }
  if (args.given("slice")) {
    const std::string text = args.get<std::string>("slice");
    if (!std::regex_match(text, std::regex(R"(\d+)")))
      throw core::UsageError("--slice: expected an index, got " + text);
    initial["slice"] = std::stoi(text);
  }
  for (const char* name : {"clip", "colour", "hide"})
    if (args.given(name)) initial[name] = args.get<std::string>(name);
  if (args.given("clip")) {
    const std::regex clip(R"(^(x|y|z|-?[\d.eE+-]+,-?[\d.eE+-]+,-?[\d.eE+-]+)(@-?[\d.eE+-]+)?$)");
    if (!std::regex_match(args.get<std::string>("clip"), clip))
      throw core::UsageError("--clip: expected x, y, z or NX,NY,NZ, optionally @POSITION, got " +
                             args.get<std::string>("clip"));
  }
  if (args.given("worst")) {
    try {
      initial["worst"] = std::stod(args.get<std::string>("worst"));
    } catch (const std::exception&) {
      throw core::UsageError("--worst: expected degrees, got " + args.get<std::string>("worst"));
    }
  }
  if ((args.given("clip") || args.given("worst") || args.given("colour")) && !has_3d)
    throw core::UsageError("--clip, --colour and --worst need a tet mesh");
  return initial;
}

std::pair<int, int> picture_size(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)x(\d+))")) || std::stoi(m[1]) < 16 || std::stoi(m[2]) < 16 ||
      std::stoi(m[1]) > 8192 || std::stoi(m[2]) > 8192)
    throw core::UsageError("--size: expected WxH between 16 and 8192 pixels, got " + text);
  return {std::stoi(m[1]), std::stoi(m[2])};
}

// The page's own words when it could not draw (its status line), for the error
// message.
std::string page_error(const std::string& dom) {
  std::smatch m;
  if (std::regex_search(dom, m, std::regex(R"(id="status">meshview: ([^<]*)<)"))) return m[1];
  return "the page did not finish drawing";
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const bool wants_png = args.given("png");
  if (!args.has_output() && !wants_png) throw core::UsageError("give -o VIEW.html, --png PICTURE.png or both");
  const auto [width, height] = picture_size(args.get<std::string>("size"));

  core::SceneOptions options;
  options.threads = args.threads();
  options.compact_above_tets = static_cast<std::size_t>(args.get<int>("compact-above"));
  core::ViewScene scene(options);
  bool has_volume = false, has_3d = false;
  // Meshes without regions (several tissues' meshes shown together) get labels 1, 2 ... in the order
  // given, named after their tissue, so that each has its own colour and toggle.
  int unlabelled = 0;
  auto label_whole = [&](const std::string& input) {
    ++unlabelled;
    scene.name_label(unlabelled, tissue_name(input));
    return unlabelled;
  };
  std::size_t points = 0, tets = 0, triangles = 0, voxels = 0;
  for (const std::string& input : args.inputs()) {
    switch (kind_of(input)) {
      case InputKind::surface: {
        core::SurfaceMesh surface = formats::read_surface(input);
        if (!surface.has_region() || args.flag("per-input")) {
          surface.region.assign(surface.n_triangles(), label_whole(input));
          surface.region2.clear();
        }
        scene.add_surface(surface, input);
        points += surface.n_vertices();
        triangles += surface.n_triangles();
        has_3d = true;
        break;
      }
      case InputKind::tet_mesh: {
        std::vector<formats::CellField> cells;
        core::TetMesh mesh = formats::read_tet_mesh(input, &cells);
        if (!mesh.has_region() || args.flag("per-input")) {
          mesh.n_tet_attributes = 1;
          mesh.tet_attributes.assign(mesh.n_tets(), label_whole(input));
        }
        scene.add_tet_mesh(mesh, mesh_fields(cells, mesh), input, args.progress("preparing " + input));
        points += mesh.n_points();
        tets += mesh.n_tets();
        has_3d = true;
        break;
      }
      case InputKind::volume: {
        const formats::VolumeInput volume = formats::read_volume_input({input}, {});
        scene.add_volume(volume.volume.to_dense(), input);
        voxels += volume.volume.geometry().voxel_count();
        has_volume = true;
        break;
      }
    }
  }

  name_labels(args, scene);  // last: the user's names win over the volumes' and the tissues'

  formats::PageOptions page;
  page.title = args.get<std::string>("title").empty() ? std::filesystem::path(args.inputs().front()).filename().string()
                                                      : args.get<std::string>("title");
  page.provenance = args.provenance();
  page.initial = initial_state(args, has_volume, has_3d);

  if (args.has_output()) formats::write_meshview_page_file(scene, page, args.output());
  if (wants_png) {
    core::CaptureOptions capture;
    const char* browser = std::getenv("MEDMESH_CHROMIUM");
    capture.browser = args.given("browser") || !browser ? args.get<std::string>("browser") : std::string(browser);
    capture.width = width;
    capture.height = height;
    capture.fragment = "picture=1&size=" + std::to_string(width) + "x" + std::to_string(height);
    std::string html = args.has_output() ? args.output() : std::string();
    std::filesystem::path temp;
    if (html.empty()) {
      temp = std::filesystem::temp_directory_path() / ("meshview-" + std::to_string(::getpid()) + ".html");
      formats::write_meshview_page_file(scene, page, temp.string());
      html = temp.string();
    }
    core::CaptureResult shot;
    try {
      shot = core::capture_page(html, args.get<std::string>("png"), capture);
    } catch (...) {
      if (!temp.empty()) std::filesystem::remove(temp);
      throw;
    }
    if (!temp.empty()) std::filesystem::remove(temp);
    if (shot.dom.find("data-meshview=\"ready\"") == std::string::npos) {
      std::filesystem::remove(args.get<std::string>("png"));
      throw core::ProcessingError(page_error(shot.dom), {args.get<std::string>("png")});
    }
    report.add("browser_seconds", shot.seconds);
  }
  report.add("points", points);
  report.add("tets", tets);
  report.add("triangles", triangles);
  report.add("voxels", voxels);
  report.add("regions", scene.description()["regions"].size());
  report.add("notes", scene.description()["notes"]);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
