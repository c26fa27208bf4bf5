#include "libcore/surface/material_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "libcore/surface/topology.h"

namespace core {

std::string position_text(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", p.x, p.y, p.z);
  return text;
}

namespace {

// Face sides as union-find nodes: 2 f + 0 is the side behind face f (its
// `region`), 2 f + 1 the side in front (its `region2`).
class SideSets {
 public:
  explicit SideSets(std::size_t faces) : parent_(2 * faces) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x)
      x = parent_[static_cast<std::size_t>(x)] =
          parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(x)])];
    return x;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

struct FaceOnEdge {
  int face = 0;
  bool is_forward = false;  // traverses the edge from its lower to its higher vertex
  double angle = 0;         // of its third corner around the edge
};

// The points less the centre of their bounding box.
std::vector<Vec3> relative_to_box_centre(const std::vector<Vec3>& points) {
  if (points.empty()) return {};
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 centre = 0.5 * (lo + hi);
  std::vector<Vec3> relative;
  relative.reserve(points.size());
  for (const Vec3& p : points) relative.push_back(p - centre);
  return relative;
}

}  // namespace

std::vector<double> material_volumes(const SurfaceMesh& mesh, const std::vector<Vec3>& points,
                                     const std::vector<std::int32_t>& labels) {
  const auto index = [&labels](std::int32_t l) -> std::ptrdiff_t {
    const auto it = std::lower_bound(labels.begin(), labels.end(), l);
    return it != labels.end() && *it == l ? it - labels.begin() : -1;
  };
  std::vector<double> volume(labels.size(), 0.0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (mesh.region[f] == mesh.region2[f]) continue;
    const auto& t = mesh.triangles[f];
    const double six_v = dot(points[static_cast<std::size_t>(t[0])],
                             cross(points[static_cast<std::size_t>(t[1])], points[static_cast<std::size_t>(t[2])]));
    if (const auto behind = index(mesh.region[f]); behind >= 0) volume[static_cast<std::size_t>(behind)] += six_v / 6.0;
    if (const auto front = index(mesh.region2[f]); front >= 0) volume[static_cast<std::size_t>(front)] -= six_v / 6.0;
  }
  return volume;
}

bool is_multi_material(const SurfaceMesh& mesh) { return mesh.has_region() && mesh.has_region2(); }

std::string MaterialCheck::summary() const {
  std::string s;
  const auto add = [&s](std::size_t n, const char* what) {
    if (n > 0) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(open_edges, "open edges");
  add(mismatched_edges, "interface mismatches");
  add(same_side_faces, "faces with one label on both sides");
  return s;
}

const MaterialSummary* MaterialCheck::find(std::int32_t label) const {
  for (const MaterialSummary& m : materials)
    if (m.label == label) return &m;
  return nullptr;
}

MaterialCheck check_materials(const SurfaceMesh& mesh, std::size_t max_listed) {
  const SurfaceTopology topology(mesh);
  MaterialCheck check;
  const std::size_t n_faces = mesh.triangles.size();
  const auto side_label = [&mesh](int node) {
    const auto f = static_cast<std::size_t>(node / 2);
    return node % 2 == 0 ? mesh.region[f] : mesh.region2[f];
  };
  std::map<std::string, std::size_t> listed;
  const auto list = [&](const std::string& kind, std::vector<int> faces, const Vec3& at, std::vector<int> vertices) {
    if (listed[kind]++ < max_listed) check.defects.push_back({kind, std::move(faces), at, std::move(vertices)});
  };

  for (std::size_t f = 0; f < n_faces; ++f) {
    if (mesh.region[f] == mesh.region2[f]) {
      ++check.same_side_faces;
      const auto& t = mesh.triangles[f];
      list("same label on both sides", {static_cast<int>(f)},
           (mesh.points[static_cast<std::size_t>(t[0])] + mesh.points[static_cast<std::size_t>(t[1])] +
            mesh.points[static_cast<std::size_t>(t[2])]) *
               (1.0 / 3),
           {});
    }
    (mesh.region2[f] == 0 ? check.outer_triangles : check.interface_triangles) += 1;
  }

  SideSets sides(n_faces);
  std::vector<int> junction_degree(mesh.points.size(), 0);
  std::vector<FaceOnEdge> around;
  for (std::size_t e = 0; e < topology.n_edges(); ++e) {
    const auto [lo, hi] = topology.edge(static_cast<int>(e));
    const Vec3 a = mesh.points[static_cast<std::size_t>(lo)], b = mesh.points[static_cast<std::size_t>(hi)];
    const Vec3 midpoint = 0.5 * (a + b);
    const IndexSpan half_edges = topology.edge_half_edges(static_cast<int>(e));
    if (half_edges.size() == 1) {
      ++check.open_edges;
      list("open edge", {half_edges[0] / 3}, midpoint, {lo, hi});
      continue;
    }
    // Order the faces around the edge: the angle of each one's third corner
    // about the axis a -> b.
    const Vec3 axis = b - a;
    const double length2 = dot(axis, axis);
    around.clear();
    Vec3 u0{}, v0{};
    for (std::size_t n = 0; n < half_edges.size(); ++n) {
      const int h = half_edges[n];
      const int f = h / 3, corner = (h % 3 + 2) % 3;
      const Vec3 c = mesh.points[static_cast<std::size_t>(
          mesh.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>(corner)])];
      Vec3 u = c - a;
      if (length2 > 0) u = u - (dot(u, axis) / length2) * axis;
      if (n == 0) {
        const double norm = std::sqrt(dot(u, u));
        u0 = norm > 0 ? (1 / norm) * u : u;
        v0 = cross(axis, u0);
        const double vn = std::sqrt(dot(v0, v0));
        if (vn > 0) v0 = (1 / vn) * v0;
      }
      around.push_back({f, topology.from(h) == lo, std::atan2(dot(u, v0), dot(u, u0))});
    }
    std::stable_sort(around.begin(), around.end(),
                     [](const FaceOnEdge& x, const FaceOnEdge& y) { return x.angle < y.angle; });
    // A face's normal turns towards increasing angle when it runs lo -> hi: its
    // front (region2) lies that way.
    std::vector<std::int32_t> met;
    for (std::size_t n = 0; n < around.size(); ++n) {
      const FaceOnEdge& x = around[n];
      const FaceOnEdge& y = around[(n + 1) % around.size()];
      const int x_side = 2 * x.face + (x.is_forward ? 1 : 0);
      const int y_side = 2 * y.face + (y.is_forward ? 0 : 1);
      const std::int32_t lx = side_label(x_side), ly = side_label(y_side);
      met.push_back(lx);
      if (lx == ly) {
        sides.join(x_side, y_side);
      } else {
        ++check.mismatched_edges;
        list("interface mismatch", {x.face, y.face}, midpoint, {lo, hi});
      }
    }
    std::sort(met.begin(), met.end());
    if (std::unique(met.begin(), met.end()) - met.begin() >= 3) {
      ++check.junction_edges;
      ++junction_degree[static_cast<std::size_t>(lo)];
      ++junction_degree[static_cast<std::size_t>(hi)];
    }
  }

  check.is_junction_vertex.assign(mesh.points.size(), 0);
  check.is_junction_corner.assign(mesh.points.size(), 0);
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    check.is_junction_vertex[v] = junction_degree[v] > 0;
    check.is_junction_corner[v] = junction_degree[v] > 0 && junction_degree[v] != 2;
    check.junction_corners += check.is_junction_corner[v] ? 1 : 0;
  }

  // Per material: faces, pieces and the volume its boundary encloses, about the
  // box centre.
  std::map<std::int32_t, MaterialSummary> materials;
  std::map<std::int32_t, std::vector<int>> roots;
  for (std::size_t f = 0; f < n_faces; ++f)
    for (int side = 0; side < 2; ++side) {
      const std::int32_t label = side == 0 ? mesh.region[f] : mesh.region2[f];
      if (label == 0 || mesh.region[f] == mesh.region2[f]) continue;
      MaterialSummary& m = materials[label];
      m.label = label;
      ++m.triangles;
      roots[label].push_back(sides.find(2 * static_cast<int>(f) + side));
    }
  std::vector<std::int32_t> labels;
  for (const auto& [label, m] : materials) labels.push_back(label);
  const std::vector<double> volumes = material_volumes(mesh, relative_to_box_centre(mesh.points), labels);
  for (std::size_t k = 0; k < labels.size(); ++k) materials[labels[k]].volume = volumes[k];
  check.sheet_of_side.resize(2 * n_faces);
  for (std::size_t n = 0; n < 2 * n_faces; ++n) check.sheet_of_side[n] = sides.find(static_cast<int>(n));
  for (auto& [label, m] : materials) {
    std::vector<int>& r = roots[label];
    std::sort(r.begin(), r.end());
    m.pieces = static_cast<std::size_t>(std::unique(r.begin(), r.end()) - r.begin());
    check.materials.push_back(m);
  }
  return check;
}

std::string first_material_defect(const MaterialCheck& check, const SurfaceMesh& mesh) {
  const auto labels = [&mesh](int f) {
    return std::to_string(mesh.region[static_cast<std::size_t>(f)]) + "|" +
           std::to_string(mesh.region2[static_cast<std::size_t>(f)]);
  };
  // Open boundaries first: they also leave mismatches where the missing face should be.
  for (const char* kind : {"open edge", "same label on both sides", "interface mismatch"})
    for (const SurfaceDefect& d : check.defects) {
      if (d.kind != kind) continue;
      const std::string at = position_text(d.position);
      if (d.kind == "interface mismatch")
        return "interfaces disagree: faces " + std::to_string(d.faces[0]) + " (" + labels(d.faces[0]) + ") and " +
               std::to_string(d.faces[1]) + " (" + labels(d.faces[1]) + ") name different materials between them at " +
               at + " (" + std::to_string(check.mismatched_edges) + " such edges)";
      if (d.kind == "open edge")
        return "a material's boundary is open: face " + std::to_string(d.faces[0]) + " (" + labels(d.faces[0]) +
               ") alone on its edge at " + at + " (" + std::to_string(check.open_edges) + " open edges)";
      return "face " + std::to_string(d.faces[0]) + " has label " +
             std::to_string(mesh.region[static_cast<std::size_t>(d.faces[0])]) + " on both sides at " + at;
    }
  return {};
}

nlohmann::json material_changes(const MaterialCheck& before, const MaterialCheck& after) {
  nlohmann::json materials = nlohmann::json::array();
  for (const MaterialSummary& b : before.materials) {
    const MaterialSummary* a = after.find(b.label);
    const double volume = a ? a->volume : 0;
    materials.push_back({{"label", b.label},
                         {"triangles_before", b.triangles},
                         {"triangles_after", a ? a->triangles : 0},
                         {"volume_before", b.volume},
                         {"volume_after", volume},
                         {"volume_change_percent", b.volume != 0 ? 100 * (volume - b.volume) / b.volume : 0.0}});
  }
  return {{"per_material", materials},
          {"junction_edges_before", before.junction_edges},
          {"junction_edges_after", after.junction_edges},
          {"junction_corners_before", before.junction_corners},
          {"junction_corners_after", after.junction_corners},
          {"consistent_after", after.is_consistent()}};
}

}  // namespace core
