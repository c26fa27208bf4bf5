#include "libcore/tetmesh/material_plc.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "libcore/errors.h"

namespace core {
namespace {

// Triangles binned on a uniform grid by their bounding boxes, for short rays.
class TriangleGrid {
 public:
  TriangleGrid(const SurfaceMesh& mesh, double cell) : mesh_(mesh), cell_(cell) {
    if (!mesh.points.empty()) lo_ = hi_ = {mesh.points[0].x, mesh.points[0].y, mesh.points[0].z};
    for (const Vec3& p : mesh.points)
      for (int a = 0; a < 3; ++a) lo_[a] = std::min(lo_[a], p[a]), hi_[a] = std::max(hi_[a], p[a]);
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1L, static_cast<long>((hi_[a] - lo_[a]) / cell_) + 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      Box a, b;
      box(mesh.triangles[f], a, b);
      for_cells(a, b, [&](std::uint64_t key) { cells_.push_back({key, static_cast<int>(f)}); });
    }
    std::sort(cells_.begin(), cells_.end());
  }

  //! The distance along unit `d` from `o` to the first face other than `self`
  //! within `length`; infinity when none.
  double first_hit(const Vec3& o, const Vec3& d, double length, int self) const {
    const Vec3 end = o + length * d;
    Box a, b;
    for (int k = 0; k < 3; ++k) a[k] = std::min(o[k], end[k]), b[k] = std::max(o[k], end[k]);
    double best = std::numeric_limits<double>::infinity();
    for_cells(a, b, [&](std::uint64_t key) {
      auto it = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(key, -1));
      for (; it != cells_.end() && it->first == key; ++it)
        if (it->second != self)
          best = std::min(best, ray_triangle(o, d, mesh_.triangles[static_cast<std::size_t>(it->second)]));
    });
    return best <= length ? best : std::numeric_limits<double>::infinity();
  }

 private:
  using Box = std::array<double, 3>;
  void box(const std::array<int, 3>& t, Box& a, Box& b) const {
    const Vec3 first = mesh_.points[static_cast<std::size_t>(t[0])];
    a = b = {first.x, first.y, first.z};
    for (int v : t)
      for (int k = 0; k < 3; ++k)
        a[k] = std::min(a[k], mesh_.points[static_cast<std::size_t>(v)][k]),
        b[k] = std::max(b[k], mesh_.points[static_cast<std::size_t>(v)][k]);
  }
  long index(double x, int axis) const {
    return std::clamp(static_cast<long>(std::floor((x - lo_[axis]) / cell_)), 0L, n_[axis] - 1);
  }
  template <class F>
  void for_cells(const Box& a, const Box& b, F&& f) const {
    for (long k = index(a[2], 2); k <= index(b[2], 2); ++k)
      for (long j = index(a[1], 1); j <= index(b[1], 1); ++j)
        for (long i = index(a[0], 0); i <= index(b[0], 0); ++i)
          f(static_cast<std::uint64_t>((k * n_[1] + j) * n_[0] + i));
  }
  // Moeller-Trumbore: the ray parameter of the hit, infinity when none (or
  // behind the origin).
  double ray_triangle(const Vec3& o, const Vec3& d, const std::array<int, 3>& t) const {
    const Vec3 p0 = mesh_.points[static_cast<std::size_t>(t[0])];
    const Vec3 e1 = mesh_.points[static_cast<std::size_t>(t[1])] - p0,
               e2 = mesh_.points[static_cast<std::size_t>(t[2])] - p0;
    const Vec3 p = cross(d, e2);
    const double det = dot(e1, p);
    if (std::abs(det) < 1e-300) return std::numeric_limits<double>::infinity();
    const Vec3 s = o - p0;
    const double u = dot(s, p) / det;
    const double tolerance = 1e-9;  // a ray through an edge counts as a hit on both faces
    if (u < -tolerance || u > 1 + tolerance) return std::numeric_limits<double>::infinity();
    const Vec3 q = cross(s, e1);
    const double v = dot(d, q) / det;
    if (v < -tolerance || u + v > 1 + tolerance) return std::numeric_limits<double>::infinity();
    const double hit = dot(e2, q) / det;
    return hit >= 0 ? hit : std::numeric_limits<double>::infinity();
  }

  const SurfaceMesh& mesh_;
  double cell_;
  std::array<double, 3> lo_{}, hi_{};
  long n_[3] = {1, 1, 1};
  std::vector<std::pair<std::uint64_t, int>> cells_;
};

struct FaceShape {
  Vec3 centroid, normal;  // unit normal
  double area = 0, longest_edge = 0;
};

FaceShape shape(const SurfaceMesh& mesh, std::size_t f) {
  const auto& t = mesh.triangles[f];
  const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])], b = mesh.points[static_cast<std::size_t>(t[1])],
             c = mesh.points[static_cast<std::size_t>(t[2])];
  FaceShape s;
  s.centroid = (1.0 / 3) * (a + b + c);
  const Vec3 n = cross(b - a, c - a);
  const double twice_area = std::sqrt(dot(n, n));
  s.area = 0.5 * twice_area;
  s.normal = twice_area > 0 ? (1 / twice_area) * n : n;
  s.longest_edge = std::sqrt(std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)}));
  return s;
}

// The sheets: per sheet, its sides by decreasing area (the best-shaped faces
// are tried first).
std::map<int, std::vector<int>> sheets_of(const SurfaceMesh& mesh, const MaterialCheck& check) {
  std::map<int, std::vector<int>> sheets;
  for (std::size_t side = 0; side < check.sheet_of_side.size(); ++side)
    sheets[check.sheet_of_side[side]].push_back(static_cast<int>(side));
  (void)mesh;
  return sheets;
}

}  // namespace

MaterialPlc material_plc(const SurfaceMesh& mesh, const MaterialCheck& check, const MaterialPlcOptions& options,
                         const std::string& name) {
  MaterialPlc result;
  Plc& plc = result.plc;
  plc.points = mesh.points;
  plc.has_facet_markers = true;
  plc.facets.resize(mesh.triangles.size());
  double edge_sum = 0;
  std::map<MaterialPair, int> marker_of;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    plc.facets[f].polygons = {{t[0], t[1], t[2]}};
    const MaterialPair pair = {mesh.region[f], mesh.region2[f]};
    const auto [it, is_new] = marker_of.try_emplace(pair, static_cast<int>(result.pairs.size()) + 1);
    if (is_new) result.pairs.push_back(pair);
    plc.facets[f].marker = it->second;
    edge_sum += shape(mesh, f).longest_edge;
  }
  const double mean_edge = mesh.triangles.empty() ? 1 : edge_sum / static_cast<double>(mesh.triangles.size());
  const TriangleGrid grid(mesh, std::max(2 * mean_edge, 1e-9));

  const auto label_of = [&mesh](int side) {
    const auto f = static_cast<std::size_t>(side / 2);
    return side % 2 == 0 ? mesh.region[f] : mesh.region2[f];
  };
  for (auto& [sheet, sides] : sheets_of(mesh, check)) {
    const std::int32_t label = label_of(sheet);
    if (mesh.region[static_cast<std::size_t>(sheet / 2)] == mesh.region2[static_cast<std::size_t>(sheet / 2)]) continue;
    if (label == 0) {
      if (options.fill_cavities) continue;
      // A sheet of the outside encloses a cavity when the volume behind its
      // faces (the material around it) is negative: its faces point into what
      // they enclose.
      double six_v = 0;
      const Vec3 ref = mesh.points[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(sides[0] / 2)][0])];
      for (const int side : sides) {
        const auto& t = mesh.triangles[static_cast<std::size_t>(side / 2)];
        const double v = dot(mesh.points[static_cast<std::size_t>(t[0])] - ref,
                             cross(mesh.points[static_cast<std::size_t>(t[1])] - ref,
                                   mesh.points[static_cast<std::size_t>(t[2])] - ref));
        six_v += side % 2 == 1 ? v : -v;
      }
      if (six_v >= 0) continue;  // the outer boundary: TetGen removes what lies outside it
    } else if (!options.with_regions) {
      continue;
    }
    std::vector<std::pair<double, int>> by_area;
    for (const int side : sides) by_area.push_back({-shape(mesh, static_cast<std::size_t>(side / 2)).area, side});
    std::sort(by_area.begin(), by_area.end());
    // The seed of largest clearance among the sheet's largest faces.
    double best_clearance = 0;
    Vec3 seed{};
    for (std::size_t n = 0; n < std::min<std::size_t>(by_area.size(), 8); ++n) {
      const int side = by_area[n].second;
      const FaceShape s = shape(mesh, static_cast<std::size_t>(side / 2));
      if (s.area <= 0) continue;
      const Vec3 d = side % 2 == 1 ? s.normal : -1.0 * s.normal;  // towards the side's material
      const double reach = 4 * s.longest_edge;
      const double hit = grid.first_hit(s.centroid, d, reach, side / 2);
      const double clearance = std::isfinite(hit) ? hit / 2 : reach / 2;
      if (clearance > best_clearance) best_clearance = clearance, seed = s.centroid + clearance * d;
    }
    if (!(best_clearance > 1e-9 * mean_edge))
      throw ProcessingError("no seed point fits inside label " + std::to_string(label) + " behind face " +
                                std::to_string(sides[0] / 2) + " at " +
                                position_text(shape(mesh, static_cast<std::size_t>(sides[0] / 2)).centroid),
                            {name});
    if (label == 0) {
      plc.holes.push_back(seed);
      ++result.hole_seeds;
    } else {
      PlcRegion region;
      region.seed = seed;
      region.attribute = label;
      plc.regions.push_back(region);
      ++result.region_seeds;
    }
  }
  return result;
}

namespace {

// The (up to two) tets of which a face is a face.
struct TetsOnFace {
  int first = -1, second = -1;
};

std::array<int, 3> sorted_corners(std::array<int, 3> k) {
  std::sort(k.begin(), k.end());
  return k;
}

constexpr int opposite[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

std::array<int, 3> tet_face(const TetMesh& tets, std::size_t t, int i) {
  const auto& q = tets.tets[t];
  return {q[static_cast<std::size_t>(opposite[i][0])], q[static_cast<std::size_t>(opposite[i][1])],
          q[static_cast<std::size_t>(opposite[i][2])]};
}

// The tets on each face, found by sorting: the faces by their sorted corners, and every tet face
// whose three corners are all on the surface (few of a fine mesh's faces) the same way, then one
// merge. A hash map of all the tets' faces took longer than TetGen's output on the frog's 17
// million tets.
std::vector<TetsOnFace> tets_on_faces(const TetMesh& tets) {
  struct Keyed {
    std::array<int, 3> key;
    int index;  // face or tet
    bool operator<(const Keyed& o) const { return key != o.key ? key < o.key : index < o.index; }
  };
  std::vector<char> on_surface(tets.points.size(), 0);
  std::vector<Keyed> faces;
  faces.reserve(tets.faces.size());
  for (std::size_t n = 0; n < tets.faces.size(); ++n) {
    faces.push_back({sorted_corners(tets.faces[n]), static_cast<int>(n)});
    for (const int v : tets.faces[n]) on_surface[static_cast<std::size_t>(v)] = 1;
  }
  std::vector<Keyed> tet_faces;
  for (std::size_t t = 0; t < tets.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const std::array<int, 3> k = tet_face(tets, t, i);
      if (on_surface[static_cast<std::size_t>(k[0])] && on_surface[static_cast<std::size_t>(k[1])] &&
          on_surface[static_cast<std::size_t>(k[2])])
        tet_faces.push_back({sorted_corners(k), static_cast<int>(t)});
    }
  std::sort(faces.begin(), faces.end());
  std::sort(tet_faces.begin(), tet_faces.end());
  std::vector<TetsOnFace> on_face(tets.faces.size());
  for (std::size_t a = 0, b = 0; a < faces.size() && b < tet_faces.size();) {
    if (faces[a].key < tet_faces[b].key) {
      ++a;
    } else if (tet_faces[b].key < faces[a].key) {
      ++b;
    } else {
      // Every copy of a face (a duplicate in TetGen's list) gets the tets.
      std::size_t end_b = b;
      while (end_b < tet_faces.size() && tet_faces[end_b].key == faces[a].key) ++end_b;
      for (const auto key = faces[a].key; a < faces.size() && faces[a].key == key; ++a) {
        TetsOnFace& on = on_face[static_cast<std::size_t>(faces[a].index)];
        for (std::size_t k = b; k < end_b; ++k) (on.first < 0 ? on.first : on.second) = tet_faces[k].index;
      }
      b = end_b;
    }
  }
  return on_face;
}

Vec3 face_centroid(const TetMesh& tets, const std::array<int, 3>& f) {
  return (1.0 / 3.0) * (tets.points[static_cast<std::size_t>(f[0])] + tets.points[static_cast<std::size_t>(f[1])] +
                        tets.points[static_cast<std::size_t>(f[2])]);
}

// TetGen may list a surface face that none of its tets has: the facet was split there by a
// Steiner point a little off it (seen once on the frog's 15 tissues, 0.03 mm off), and the list
// kept the face from before. Such faces are replaced by the tets' faces between the same two
// materials around their corners (each contains one of those corners, as a split leaves the
// face's edges' points on it): the faces that do separate the materials there.
void replace_unrecovered(TetMesh& tets, const std::vector<MaterialPair>& pairs, std::vector<TetsOnFace>& on_face,
                         MaterialFaces& result, std::size_t max_listed) {
  std::vector<std::size_t> lost;
  for (std::size_t n = 0; n < tets.faces.size(); ++n) {
    const int marker = tets.face_marker.empty() ? 0 : tets.face_marker[n];
    if (on_face[n].first < 0 && marker >= 1 && static_cast<std::size_t>(marker) <= pairs.size()) lost.push_back(n);
  }
  if (lost.empty() || !tets.has_region()) return;
  std::vector<int> corners;
  std::vector<std::array<double, 2>> lost_pairs;  // as tet attributes, ascending
  for (const std::size_t n : lost) {
    for (const int v : tets.faces[n]) corners.push_back(v);
    const MaterialPair pair = pairs[static_cast<std::size_t>(tets.face_marker[n] - 1)];
    lost_pairs.push_back({double(std::min(pair[0], pair[1])), double(std::max(pair[0], pair[1]))});
    if (result.unrecovered.size() < max_listed) {
      MaterialFaces::Mismatch m;
      m.face = n;
      m.centroid = face_centroid(tets, tets.faces[n]);
      m.pair = pair;
      result.unrecovered.push_back(m);
    }
  }
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  const auto is_corner = [&corners](int v) { return std::binary_search(corners.begin(), corners.end(), v); };

  // The tets' faces through those corners (both tets of such a face have the corner), and the
  // faces listed there already.
  std::vector<std::pair<std::array<int, 3>, int>> around;  // sorted corners, tet
  for (std::size_t t = 0; t < tets.tets.size(); ++t)
    for (int i = 0; i < 4; ++i) {
      const std::array<int, 3> f = tet_face(tets, t, i);
      if (is_corner(f[0]) || is_corner(f[1]) || is_corner(f[2]))
        around.push_back({sorted_corners(f), static_cast<int>(t)});
    }
  std::sort(around.begin(), around.end());
  std::vector<std::array<int, 3>> listed;
  for (const auto& f : tets.faces)
    if (is_corner(f[0]) || is_corner(f[1]) || is_corner(f[2])) listed.push_back(sorted_corners(f));
  std::sort(listed.begin(), listed.end());

  std::vector<char> is_lost(tets.faces.size(), 0);
  for (const std::size_t n : lost) is_lost[n] = 1;
  std::vector<std::array<int, 3>> faces;
  std::vector<int> markers;
  std::vector<TetsOnFace> on;
  for (std::size_t n = 0; n < tets.faces.size(); ++n)
    if (!is_lost[n]) faces.push_back(tets.faces[n]), markers.push_back(tets.face_marker[n]), on.push_back(on_face[n]);
  for (std::size_t a = 0; a < around.size();) {
    std::size_t b = a + 1;
    while (b < around.size() && around[b].first == around[a].first) ++b;
    // A face of two tets of different materials, or of one tet (the outer boundary, material 0 beyond).
    if ((b == a + 1 || b == a + 2) && !std::binary_search(listed.begin(), listed.end(), around[a].first)) {
      const int t1 = around[a].second, t2 = b == a + 2 ? around[a + 1].second : -1;
      const double a1 = tets.region(static_cast<std::size_t>(t1)),
                   a2 = t2 >= 0 ? tets.region(static_cast<std::size_t>(t2)) : 0.0;
      const std::array<double, 2> pair = {std::min(a1, a2), std::max(a1, a2)};
      if (a1 != a2 && std::find(lost_pairs.begin(), lost_pairs.end(), pair) != lost_pairs.end()) {
        int marker = 0;
        for (std::size_t k = 0; k < pairs.size() && marker == 0; ++k)
          if (double(std::min(pairs[k][0], pairs[k][1])) == pair[0] &&
              double(std::max(pairs[k][0], pairs[k][1])) == pair[1])
            marker = static_cast<int>(k) + 1;
        faces.push_back(around[a].first);
        markers.push_back(marker);
        on.push_back({t1, t2});
        ++result.replacement_faces;
      }
    }
    a = b;
  }
  result.unrecovered_faces = lost.size();
  tets.faces = std::move(faces);
  tets.face_marker = std::move(markers);
  on_face = std::move(on);
}

}  // namespace

MaterialFaces material_faces(TetMesh& tets, const std::vector<MaterialPair>& pairs, std::size_t max_listed) {
  MaterialFaces result;
  std::vector<TetsOnFace> on_face = tets_on_faces(tets);
  replace_unrecovered(tets, pairs, on_face, result, max_listed);
  result.faces = tets.faces.size();
  const auto attribute = [&tets](int tet) {
    return tet < 0 || !tets.has_region() ? -1.0 : tets.region(static_cast<std::size_t>(tet));
  };
  const auto note_mismatch = [&](std::size_t n, MaterialPair pair) {
    ++result.mismatched_faces;
    if (result.mismatches.size() >= max_listed) return;
    MaterialFaces::Mismatch m;
    m.face = n;
    const auto& f = tets.faces[n];
    m.centroid =
        (1.0 / 3.0) * (tets.points[static_cast<std::size_t>(f[0])] + tets.points[static_cast<std::size_t>(f[1])] +
                       tets.points[static_cast<std::size_t>(f[2])]);
    m.pair = pair;
    m.tet_attributes[0] = attribute(on_face[n].first);
    m.tet_attributes[1] = attribute(on_face[n].second);
    result.mismatches.push_back(m);
  };
  for (std::size_t n = 0; n < tets.faces.size(); ++n) {
    const int marker = tets.face_marker.empty() ? 0 : tets.face_marker[n];
    if (marker < 1 || static_cast<std::size_t>(marker) > pairs.size()) {
      note_mismatch(n, {0, 0});  // not on the surface: TetGen made it up
      continue;
    }
    const auto [region, region2] = pairs[static_cast<std::size_t>(marker - 1)];
    const std::int32_t label = std::max(region, region2);
    const bool is_outer = region == 0 || region2 == 0;
    if (!is_outer) ++result.interface_faces;
    tets.face_marker[n] = label;
    auto& face = tets.faces[n];
    const TetsOnFace on = on_face[n];
    const double a1 = attribute(on.first), a2 = attribute(on.second);
    const std::int32_t other = std::min(region, region2);  // 0 outside: a filled cavity's tets have attribute 0
    const bool is_pair = on.second >= 0 && ((a1 == label && a2 == other) || (a1 == other && a2 == label));
    const bool is_alone = is_outer && on.first >= 0 && on.second < 0 && a1 == label;
    if (!is_pair && !is_alone) {
      note_mismatch(n, {region, region2});
      continue;
    }
    // The normal goes into the tet of `label`, towards its corner off the face.
    const auto& tet = tets.tets[static_cast<std::size_t>(a1 == label ? on.first : on.second)];
    int apex = tet[0];
    for (const int v : tet)
      if (v != face[0] && v != face[1] && v != face[2]) apex = v;
    const Vec3 a = tets.points[static_cast<std::size_t>(face[0])];
    if (dot(cross(tets.points[static_cast<std::size_t>(face[1])] - a,
                  tets.points[static_cast<std::size_t>(face[2])] - a),
            tets.points[static_cast<std::size_t>(apex)] - a) < 0)
      std::swap(face[1], face[2]);
  }
  return result;
}

std::string mismatch_text(const MaterialFaces::Mismatch& m) {
  const auto side = [](double a) {
    if (a < 0) return std::string("none");
    char text[32];
    std::snprintf(text, sizeof text, "%g", a);
    return std::string(text);
  };
  const std::string where = "face " + std::to_string(m.face) + " at " + position_text(m.centroid);
  const std::string tets = "tets of " + side(m.tet_attributes[0]) + " and " + side(m.tet_attributes[1]);
  if (m.pair[0] == 0 && m.pair[1] == 0) return where + ", on no surface face, lies on " + tets;
  return where + " between labels " + std::to_string(m.pair[0]) + "|" + std::to_string(m.pair[1]) + " lies on " + tets;
}

}  // namespace core
