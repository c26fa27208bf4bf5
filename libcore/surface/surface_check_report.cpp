#include "libcore/surface/surface_check_report.h"

#include <sstream>

#include "libcore/cli/report.h"

namespace core {
namespace {

// The counts in a fixed order, as JSON keys and text labels; defect_counts uses the defect kinds.
struct Count {
  const char* key;
  const char* kind;
  std::size_t SurfaceCheck::*member;
};
constexpr Count counts[] = {
    {"boundary_edges", "boundary edge", &SurfaceCheck::boundary_edges},
    {"non_manifold_edges", "non-manifold edge", &SurfaceCheck::non_manifold_edges},
    {"non_manifold_vertices", "non-manifold vertex", &SurfaceCheck::non_manifold_vertices},
    {"inconsistent_edges", "inconsistent edge", &SurfaceCheck::inconsistent_edges},
    {"misoriented_shells", "misoriented shell", &SurfaceCheck::misoriented_shells},
    {"self_intersecting_pairs", "self-intersection", &SurfaceCheck::self_intersecting_pairs},
    {"degenerate_triangles", "degenerate triangle", &SurfaceCheck::degenerate_triangles},
    {"needle_triangles", "needle triangle", &SurfaceCheck::needle_triangles},
    {"duplicate_vertices", "duplicate vertex", &SurfaceCheck::duplicate_vertices},
    {"duplicate_triangles", "duplicate triangle", &SurfaceCheck::duplicate_triangles},
    {"isolated_vertices", "isolated vertex", &SurfaceCheck::isolated_vertices},
};

const char* yes_no(bool b) { return b ? "yes" : "no"; }

}  // namespace

nlohmann::json surface_check_to_json(const SurfaceCheck& check) {
  nlohmann::json j;
  j["vertices"] = check.vertices;
  j["triangles"] = check.triangles;
  j["is_clean"] = check.is_clean();
  j["summary"] = check.summary();
  j["is_watertight"] = check.is_watertight();
  j["is_edge_manifold"] = check.is_edge_manifold();
  j["is_vertex_manifold"] = check.is_vertex_manifold();
  j["is_consistently_oriented"] = check.is_consistently_oriented();
  j["is_self_intersecting"] = check.self_intersections_checked ? nlohmann::json(check.is_self_intersecting()) : nlohmann::json();
  nlohmann::json by_kind = nlohmann::json::object();
  for (const Count& c : counts) {
    j[c.key] = check.*c.member;
    by_kind[c.kind] = check.*c.member;
  }
  j["min_face_angle"] = check.min_face_angle;
  j["shells"] = check.shells;
  j["genus"] = check.genus;
  j["euler_characteristic"] = check.euler_characteristic;
  j["enclosed_volume"] = check.enclosed_volume;
  j["self_intersections_checked"] = check.self_intersections_checked;
  j["defect_counts"] = by_kind;
  nlohmann::json shells = nlohmann::json::array();
  for (const ShellSummary& s : check.shell_list)
    shells.push_back({{"faces", s.faces}, {"first_face", s.first_face}, {"is_closed", s.is_closed},
                      {"is_manifold", s.is_manifold}, {"genus", s.genus}, {"volume", s.volume},
                      {"depth", s.depth}, {"is_outward", s.is_outward}});
  j["shell_list"] = shells;
  nlohmann::json defects = nlohmann::json::array();
  for (const SurfaceDefect& d : check.defects)
    defects.push_back({{"kind", d.kind}, {"faces", d.faces}, {"vertices", d.vertices},
                       {"position", {d.position.x, d.position.y, d.position.z}}});
  j["defects"] = defects;
  return j;
}

std::string surface_check_to_text(const SurfaceCheck& check, const std::string& name) {
  using cli::format_number;
  std::ostringstream out;
  out << name << ": " << check.vertices << " vertices, " << check.triangles << " triangles, " << check.shells
      << (check.shells == 1 ? " shell" : " shells") << "\n";
  out << "  clean:                 " << (check.is_clean() ? "yes" : "no (" + check.summary() + ")") << "\n";
  out << "  watertight:            " << yes_no(check.is_watertight()) << "\n";
  out << "  edge-manifold:         " << yes_no(check.is_edge_manifold()) << "\n";
  out << "  vertex-manifold:       " << yes_no(check.is_vertex_manifold()) << "\n";
  out << "  consistently oriented: " << yes_no(check.is_consistently_oriented()) << "\n";
  out << "  self-intersecting:     "
      << (check.self_intersections_checked ? yes_no(check.is_self_intersecting()) : "not checked") << "\n";
  out << "  genus:                 " << (check.genus >= 0 ? std::to_string(check.genus) : "undefined") << "\n";
  out << "  Euler characteristic:  " << check.euler_characteristic << "\n";
  out << "  enclosed volume:       " << format_number(check.enclosed_volume, 10) << " mm^3\n";
  out << "  min face angle:        " << format_number(check.min_face_angle) << " deg\n";
  for (const Count& c : counts) {
    std::string label = c.key;
    for (auto& ch : label)
      if (ch == '_') ch = ' ';
    out << "  " << label << ":" << std::string(label.size() < 23 ? 24 - label.size() : 1, ' ') << check.*c.member << "\n";
  }
  if (check.shell_list.size() > 1 || (check.shell_list.size() == 1 && !check.is_clean())) {
    out << "shells (faces, closed, genus, volume mm^3, depth, outward):\n";
    for (std::size_t s = 0; s < check.shell_list.size(); ++s) {
      const ShellSummary& sh = check.shell_list[s];
      out << "  " << s << ": " << sh.faces << ", " << yes_no(sh.is_closed) << ", "
          << (sh.genus >= 0 ? std::to_string(sh.genus) : "-") << ", " << format_number(sh.volume, 10) << ", "
          << sh.depth << ", " << yes_no(sh.is_outward) << "\n";
    }
  }
  if (!check.defects.empty()) {
    out << "defects (kind: faces at x y z):\n";
    for (const SurfaceDefect& d : check.defects) {
      out << "  " << d.kind << ":";
      for (int f : d.faces) out << " " << f;
      out << " at " << format_number(d.position.x, 8) << " " << format_number(d.position.y, 8) << " "
          << format_number(d.position.z, 8) << "\n";
    }
  }
  return out.str();
}

}  // namespace core
