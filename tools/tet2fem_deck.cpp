// tet2fem's options and run (tet2fem_deck.h): a solver deck of a tet mesh, with its regions'
// element sets, boundary and interface surfaces, node sets and materials (Abaqus/CalculiX,
// Nastran, Ansys, Gmsh, FEBio, VTU, Medit).

#include "tools/tet2fem_deck.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <optional>

#include "formats/fem_tables.h"
#include "formats/mesh_io.h"
#include "formats/tet_writers.h"
#include "libcore/errors.h"
#include "libcore/fem/quadratic.h"
#include "libcore/geometry/exact_predicates.h"
#include "libcore/io/log.h"
#include "libcore/util/peak_memory.h"
#include "libcore/util/seconds_since.h"

namespace tet2fem {
namespace {

double parse_value(const std::string& text, const std::string& item) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
    throw core::UsageError("--material " + item + ": '" + text + "' is not a number (expected L=E,NU[,RHO])");
  return value;
}

// "3=0.01,0.45" or "3=17000,0.3,1.9e-9"
std::pair<int, core::fem::Material> parse_material(const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos) throw core::UsageError("--material " + item + ": expected L=E,NU[,RHO]");
  const std::string label_text = item.substr(0, eq);
  char* end = nullptr;
  const long label = std::strtol(label_text.c_str(), &end, 10);
  if (label_text.empty() || *end != '\0' || label < -2147483647L || label > 2147483647L)
    throw core::UsageError("--material " + item + ": '" + label_text + "' is not a label");
  std::vector<std::string> values;
  std::size_t start = eq + 1;
  while (true) {
    const auto comma = item.find(',', start);
    values.push_back(item.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() < 2 || values.size() > 3) throw core::UsageError("--material " + item + ": expected L=E,NU[,RHO]");
  core::fem::Material m;
  m.youngs_modulus = parse_value(values[0], item);
  m.poisson_ratio = parse_value(values[1], item);
  if (values.size() == 3) m.density = parse_value(values[2], item);
  core::fem::check_material(m, "label " + label_text);
  return {static_cast<int>(label), m};
}

core::fem::ModelSpec model_spec(const core::cli::Args& args) {
  core::fem::ModelSpec spec;
  if (args.given("names")) spec.names = formats::read_region_names_csv(args.get<std::string>("names"));
  if (args.given("materials")) spec.materials = formats::read_materials_csv(args.get<std::string>("materials"));
  for (const std::string& item : args.list("material")) {
    auto [label, material] = parse_material(item);
    spec.materials[label] = material;  // --material overrides the table's entry
  }
  return spec;
}

nlohmann::json region_report(const core::fem::FeModel& model) {
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& r : model.regions) {
    nlohmann::json j = {{"label", r.label},
                        {"name", r.name},
                        {"elements", r.count},
                        {"nodes", core::fem::nodes_of(model, r).size()},
                        {"element_set", r.element_set()}};
    if (r.material >= 0) j["material"] = model.materials[r.material].name;
    regions.push_back(j);
  }
  return regions;
}

nlohmann::json surface_report(const std::vector<core::fem::FaceSet>& sets) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : sets) out.push_back({{"name", s.name}, {"faces", s.faces.size()}, {"area", s.area}});
  return out;
}

nlohmann::json material_report(const core::fem::FeModel& model) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : model.materials) {
    nlohmann::json j = {{"name", m.name}, {"E", m.youngs_modulus}, {"nu", m.poisson_ratio}};
    if (m.density > 0) j["density"] = m.density;
    out.push_back(j);
  }
  return out;
}

// --order: 10-node elements (midside nodes onto --surface, checked), or back to 4-node ones.
// A tet that repeats a node or whose four nodes are coplanar has no volume: its element's Jacobian
// is zero, which every solver refuses, so a deck holding it would fail only when it is run. (An
// inverted tet is only warned about: its volume is there, its node order is a writer's choice.)
// The exact predicate is asked only where the double volume is not clearly positive.
void check_no_zero_volume_tets(const core::TetMesh& mesh, const std::string& input) {
  for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
    const std::array<int, 4>& t = mesh.tets[i];
    const bool repeats = t[0] == t[1] || t[0] == t[2] || t[0] == t[3] || t[1] == t[2] || t[1] == t[3] || t[2] == t[3];
    if (!repeats) {
      const core::Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]], &d = mesh.points[t[3]];
      if (core::dot(core::cross(b - a, c - a), d - a) > 0 || core::orientation(a, b, c, d) != 0) continue;
    }
    throw core::InputError("tet " + std::to_string(i + 1) + " (counting from 1) " +
                               (repeats ? "repeats a node" : "has four coplanar nodes") +
                               ": a zero-volume element, which solvers refuse",
                           {input});
  }
}

nlohmann::json apply_order(const core::cli::Args& args, core::TetMesh& mesh) {
  const std::string order = args.get<std::string>("order");
  if (args.given("surface") && order != "2") throw core::UsageError("--surface needs --order 2");
  if (order == "1") core::make_linear(mesh);
  if (order != "2" || mesh.is_quadratic()) {
    if (args.given("surface")) core::log::warn("the mesh is already quadratic: --surface is not used");
    return nullptr;
  }
  std::optional<core::SurfaceMesh> surface;
  if (args.given("surface")) surface = formats::read_surface(args.get<std::string>("surface"));
  core::QuadraticParams params;
  params.min_jacobian_ratio = args.get<double>("min-jacobian-ratio");
  params.threads = args.threads();
  const core::QuadraticReport q = core::make_quadratic(mesh, surface ? &*surface : nullptr, params);
  nlohmann::json j = {{"midside_nodes", q.midside_nodes}, {"boundary_midside", q.boundary_midside}};
  if (surface) {
    j["surface"] = args.get<std::string>("surface");
    j["midside_projected"] = q.midside_projected;
    j["midside_curved"] = q.midside_curved;
    j["midside_straightened"] = q.midside_straightened;
    j["midside_on_junction"] = q.midside_on_junction;
    j["midside_far"] = q.midside_far;
    j["midside_no_surface"] = q.midside_no_surface;
    j["max_move"] = q.max_move;
    j["min_jacobian_ratio"] = q.min_jacobian_ratio;
    if (q.midside_far > 0)
      core::log::warn(std::to_string(q.midside_far) + " boundary midside nodes are far from " +
                      args.get<std::string>("surface") + " and stay straight: is it this mesh's surface?");
  }
  return j;
}

}  // namespace

core::cli::Spec spec() {
  return core::cli::Spec("tet2fem", "solver deck of a tet mesh, with sets, surfaces and materials")
      .input("mesh",
             "tet mesh with its region per tet (TetGen basename or "
             ".ele/.node, .vtk, .vtu)")
      .output("deck; its extension picks the format: " + formats::tet_writer_list())
      .optional("names",
                "region names, a CSV of 'label,name' (default: names "
                "the mesh carries, else the label)")
      .list("material",
            "L=E,NU[,RHO]: material of label L (E and RHO in the "
            "deck's units; repeatable)")
      .optional("materials",
                "materials, a CSV of 'label,name,E,nu,density' "
                "(density may be empty)")
      .option("units", "mm",
              "mm: mm, N, MPa, t/mm^3; m: coordinates scaled to m, and N, Pa, "
              "kg/m^3",
              core::cli::one_of({"mm", "m"}))
      .option("msh-version", "4.1", "Gmsh file format version of .msh", core::cli::one_of({"4.1", "2.2"}))
      .option("order", "keep", "element order: 1 (4-node tets), 2 (10-node) or keep the input's",
              core::cli::one_of({"keep", "1", "2"}))
      .optional("surface",
                "with --order 2: the tissue's surface (.ply); boundary and interface midside nodes go onto it, "
                "or, where it holds the edge (the mesh's own boundary: vol2tet's OUT.surf.ply, surf2tet's input), "
                "onto the curve its vertex normals give")
      .option("min-jacobian-ratio", 0.5,
              "with --order 2: a moved midside node goes back onto its straight edge when an element's det J "
              "(at corners and integration points) falls below this fraction of the straight element's",
              core::cli::in_range(0.0, 1.0))
      .optional("image", "CT image for per-element materials, in HU (.vdb or any dcm2vol input)")
      .optional("density", "with --image: density law 'A+B*HU', g/cm^3")
      .optional("modulus", "with --image: modulus law 'C*rho^D', in the deck's stress unit (MPa with --units mm)")
      .option("bins", 64, "with --image: materials at most (equal ranges of E)", core::cli::at_least(1))
      .option("poisson", 0.3, "with --image: Poisson's ratio of the image's materials",
              core::cli::in_range(-0.99, 0.49))
      .example(
          "tet2fem frog.1 --names frog-labels.csv --materials tissues.csv "
          "-o frog.inp")
      .example("tet2fem spleen.vtk --material 1=0.01,0.45,1.05e-9 -o spleen.bdf")
      .example("tet2fem liver.1 --order 2 --surface liver_smooth.ply --material 1=0.01,0.45 -o liver.inp")
      .example("tet2fem femur.1 --image ct.vdb --density '0.0+0.0008*HU' --modulus '6850*rho^1.49' -o femur.inp")
      .example(
          "tet2fem brain.1 --material 1=0.003,0.49 --material "
          "2=0.001,0.49 -o brain.msh --msh-version 2.2");
}

void run(const core::cli::Args& args, core::cli::Report& report, ImageStepFactory image_step) {
  // Blocks of 1 MiB and more are mapped for each allocation and unmapped when freed, so that the
  // memory of the reader's and the face passes' temporaries goes back to the system at once
  // (glibc's threshold grows to 32 MiB after the first large free, and the heap below it stays
  // resident).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  const std::string& output = args.output();
  const formats::TetWriter* writer = formats::find_tet_writer(output);
  if (!writer || output == "-")
    throw core::UsageError(
        "unknown deck format '" + formats::extension_of(output) + "' (formats: " + formats::tet_writer_list() + ")",
        {output});
  core::fem::ModelSpec spec = model_spec(args);
  const std::unique_ptr<ImageStep> image = image_step(args);
  nlohmann::json timing;
  auto start = std::chrono::steady_clock::now();
  // A deck's surfaces come from the model's own face pass: a TetGen mesh's .face is not read.
  formats::TetReadOptions read;
  read.with_faces = !writer->needs_model;
  read.threads = args.threads();
  core::TetMesh mesh = formats::read_tet_mesh(args.input(), nullptr, read);
  if (mesh.tets.empty()) throw core::InputError("mesh has no tetrahedra", {args.input()});
  check_no_zero_volume_tets(mesh, args.input());
  timing["read"] = core::seconds_since(start);
  start = std::chrono::steady_clock::now();
  const nlohmann::json order_report = apply_order(args, mesh);
  if (!order_report.is_null()) timing["order"] = core::seconds_since(start);
  nlohmann::json image_report;
  if (image) {
    start = std::chrono::steady_clock::now();
    image_report = image->apply(mesh, spec);
    timing["image"] = core::seconds_since(start);
  }

  if (writer->needs_model) {
    // A deck's surfaces come from the model's own face pass: the mesh's boundary triangles are not
    // written, so their memory goes before the model is built.
    mesh.faces = {};
    mesh.face_marker = {};
  }
  start = std::chrono::steady_clock::now();
  spec.threads = args.threads();
  const core::fem::FeModel model = core::fem::build_fe_model(mesh, spec);
  timing["model"] = core::seconds_since(start);
  if (!model.has_materials())
    core::log::warn(
        "no materials given: the deck has sets and surfaces, but "
        "no materials or sections");
  for (const auto& [label, material] : spec.materials) {
    bool is_used = false;
    for (const auto& r : model.regions) is_used = is_used || r.label == label;
    if (!is_used) core::log::warn("label " + std::to_string(label) + " of the materials is not in the mesh");
  }
  if (model.inverted_elements > 0)
    core::log::warn(std::to_string(model.inverted_elements) + " elements have a non-positive volume (" + args.input() +
                    ")");

  start = std::chrono::steady_clock::now();
  formats::TetWriteOptions options;
  options.provenance = args.provenance();
  options.units =
      args.get<std::string>("units") == "m" ? core::fem::UnitSystem::metre : core::fem::UnitSystem::millimetre;
  options.msh_version = args.get<std::string>("msh-version");
  std::size_t rounded_reals = 0;
  options.rounded_reals = &rounded_reals;
  options.threads = args.threads();
  core::io::OutputSet outputs;
  const auto written = formats::write_tet_mesh(model, output, outputs, options);
  outputs.commit_all();
  timing["write"] = core::seconds_since(start);

  report.add("input", args.input());
  report.add("format", writer->name);
  report.add("outputs", written);
  report.add("points", mesh.n_points());
  report.add("tets", mesh.n_tets());
  report.add("order", mesh.is_quadratic() ? 2 : 1);
  if (!order_report.is_null()) report.add("quadratic", order_report);
  if (!image_report.is_null()) report.add("image_materials", image_report);
  report.add("units", core::fem::units_text(options.units));
  report.add("regions", region_report(model));
  report.add("surfaces", surface_report(model.boundaries));
  report.add("interfaces", surface_report(model.interfaces));
  report.add("materials", material_report(model));
  report.add("inverted_elements", model.inverted_elements);
  report.add("nonmanifold_faces", model.nonmanifold_faces);
  report.add("rounded_reals", rounded_reals);
  report.add("timing", timing);
  report.add("peak_memory_bytes", core::peak_memory_bytes());
}

}  // namespace tet2fem
