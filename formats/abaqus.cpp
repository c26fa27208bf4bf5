#include "formats/abaqus.h"

#include <algorithm>
#include <vector>

#include "formats/deck_text_detail.h"
#include "libcore/errors.h"

namespace formats {
namespace {

using detail::DeckText;

// CalculiX reads at most 20 characters of a real (Fortran f20.0).
constexpr int kRealWidth = 20;

void write_header(DeckText& text, const core::fem::FeModel& model, const TetWriteOptions& options) {
  const core::TetMesh& mesh = *model.mesh;
  text << "** Abaqus/CalculiX model written by medmesh (no step: *INCLUDE, "
          "INPUT=this file from an analysis)\n";
  if (!options.provenance.empty()) detail::comment_lines(text, "** ", options.provenance);
  text << "** units: " << core::fem::units_text(options.units) << '\n';
  text << "** nodes: ";
  text.integer(static_cast<long long>(mesh.n_points())) << ", elements: ";
  text.integer(static_cast<long long>(mesh.n_tets())) << (mesh.is_quadratic() ? " C3D10\n" : " C3D4\n");
  for (const auto& r : model.regions) {
    text << "** region ";
    text.integer(r.label) << ' ' << r.name << ": ";
    text.integer(static_cast<long long>(r.count)) << " elements";
    if (r.material >= 0) text << ", material " << model.materials[r.material].name;
    text << '\n';
  }
}

// Pieces of the node and element lists, formatted side by side (write_pieces).
constexpr std::size_t kNodesPerPiece = 8192;
constexpr std::size_t kElementsPerPiece = 8192;

void write_nodes(DeckText& text, const core::TetMesh& mesh, double scale, int threads) {
  text << "*NODE\n";
  const std::size_t n = mesh.n_points();
  detail::write_pieces(text, (n + kNodesPerPiece - 1) / kNodesPerPiece, threads, [&](std::size_t k, DeckText& piece) {
    for (std::size_t i = k * kNodesPerPiece; i < std::min(n, (k + 1) * kNodesPerPiece); ++i) {
      const core::Vec3& p = mesh.points[i];
      piece.integer(static_cast<long long>(i + 1)) << ", ";
      piece.real_within(p.x * scale, kRealWidth) << ", ";
      piece.real_within(p.y * scale, kRealWidth) << ", ";
      piece.real_within(p.z * scale, kRealWidth) << '\n';
    }
  });
}

// The elements region by region (each under its *ELEMENT line), in pieces that never span regions.
void write_elements(DeckText& text, const core::fem::FeModel& model, int threads) {
  const core::TetMesh& mesh = *model.mesh;
  const char* type = mesh.is_quadratic() ? "C3D10" : "C3D4";
  struct Piece {
    std::size_t region, begin, end;  // model.elements[begin, end)
  };
  std::vector<Piece> pieces;
  for (std::size_t r = 0; r < model.regions.size(); ++r) {
    const auto& region = model.regions[r];
    for (std::size_t i = region.first; i < region.first + region.count; i += kElementsPerPiece)
      pieces.push_back({r, i, std::min(i + kElementsPerPiece, region.first + region.count)});
  }
  detail::write_pieces(text, pieces.size(), threads, [&](std::size_t k, DeckText& piece) {
    const Piece& p = pieces[k];
    if (p.begin == model.regions[p.region].first)
      piece << "*ELEMENT, TYPE=" << type << ", ELSET=" << model.regions[p.region].element_set() << '\n';
    for (std::size_t i = p.begin; i < p.end; ++i) {
      const auto t = static_cast<std::size_t>(model.elements[i]);
      piece.integer(static_cast<long long>(t + 1));
      for (int v : mesh.tets[t]) piece << ", ", piece.integer(v + 1LL);
      if (mesh.is_quadratic())
        for (int v : mesh.midside[t]) piece << ", ", piece.integer(v + 1LL);
      piece << '\n';
    }
  });
}

void write_node_set(DeckText& text, const std::string& name, const std::vector<std::int32_t>& nodes) {
  text << "*NSET, NSET=" << name << '\n';
  detail::integer_lines(text, nodes.size(), 16, 1, [&nodes](std::size_t i) { return nodes[i]; });
}

void write_surface(DeckText& text, const core::fem::FaceSet& set) {
  text << "*SURFACE, NAME=" << set.name << ", TYPE=ELEMENT\n";
  static constexpr const char* kFace[4] = {", S1\n", ", S2\n", ", S3\n", ", S4\n"};
  for (const auto f : set.faces) text.integer(f.element + 1LL) << kFace[f.face];
}

void write_materials(DeckText& text, const core::fem::FeModel& model) {
  for (const auto& m : model.materials) {
    text << "*MATERIAL, NAME=" << m.name << "\n*ELASTIC\n";
    text.real_within(m.youngs_modulus, kRealWidth) << ", ";
    text.real_within(m.poisson_ratio, kRealWidth) << '\n';
    if (m.density > 0) {
      text << "*DENSITY\n";
      text.real_within(m.density, kRealWidth) << '\n';
    }
  }
  if (model.has_element_materials()) {
    for (const auto& set : model.material_sets) {
      text << "*ELSET, ELSET=" << set.name << '\n';
      detail::integer_lines(text, set.elements.size(), 16, 1, [&set](std::size_t i) { return set.elements[i]; });
    }
    for (const auto& set : model.material_sets)
      text << "*SOLID SECTION, ELSET=" << set.name << ", MATERIAL=" << model.materials[set.material].name << '\n';
    return;
  }
  for (const auto& r : model.regions)
    if (r.material >= 0)
      text << "*SOLID SECTION, ELSET=" << r.element_set() << ", MATERIAL=" << model.materials[r.material].name << '\n';
}

}  // namespace

void write_abaqus_deck(const core::TetMesh& mesh, const core::fem::FeModel* model, const std::string& path,
                       core::io::OutputSet& outputs, const TetWriteOptions& options) {
  if (!model) throw core::OutputError("an Abaqus deck needs the mesh's FE model", {path});
  DeckText text(outputs.add(path).stream());
  write_header(text, *model, options);
  write_nodes(text, mesh, core::fem::length_scale(options.units), options.threads);
  write_elements(text, *model, options.threads);
  // Sets, one piece each: the regions' node sets, then each face set's nodes and surface.
  const std::size_t n_regions = model->regions.size(), n_boundaries = model->boundaries.size();
  const std::size_t n_sets = n_regions + n_boundaries + model->interfaces.size();
  detail::write_pieces(text, n_sets, options.threads, [&](std::size_t k, DeckText& piece) {
    if (k < n_regions) {
      const auto& r = model->regions[k];
      write_node_set(piece, "N" + r.element_set(), core::fem::nodes_of(*model, r));
      return;
    }
    const auto& set = k < n_regions + n_boundaries ? model->boundaries[k - n_regions]
                                                   : model->interfaces[k - n_regions - n_boundaries];
    write_node_set(piece, "N" + set.name, core::fem::nodes_of(*model, set));
    write_surface(piece, set);
  });
  write_materials(text, *model);
  text.flush();
  detail::warn_rounded(text.rounded(), "the 20 characters CalculiX reads", path, options.rounded_reals);
}

}  // namespace formats
