#include "libcore/surface/shell_nesting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "libcore/errors.h"
#include "libcore/geometry/exact_predicates.h"
#include "libcore/surface/topology.h"

namespace core {
namespace {

struct Box {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
  Vec3 hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  void add(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void add(const Box& b) {
    add(b.lo);
    add(b.hi);
  }
  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  bool contains(const Box& b) const { return contains(b.lo) && contains(b.hi); }
};

// The faces of one shell with their bounding boxes, for repeated point tests.
struct ShellFaces {
  const SurfaceMesh* mesh = nullptr;
  std::vector<int> faces;
  std::vector<Box> boxes;  // per face
  Box box;                 // of the shell
};

ShellFaces index_faces(const SurfaceMesh& mesh, std::vector<int> faces) {
  ShellFaces s;
  s.mesh = &mesh;
  s.faces = std::move(faces);
  s.boxes.reserve(s.faces.size());
  for (int f : s.faces) {
    Box b;
    for (int v : mesh.triangles[static_cast<std::size_t>(f)]) b.add(mesh.points[static_cast<std::size_t>(v)]);
    s.boxes.push_back(b);
    s.box.add(b);
  }
  return s;
}

enum class Crossing { none, crosses, degenerate, on_face };

// Whether segment pq crosses triangle abc, with exact predicates only. Any contact with an edge or
// vertex of the triangle counts as degenerate: the caller then tries another ray.
Crossing segment_crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int s1 = orientation(p, q, a, b), s2 = orientation(p, q, b, c), s3 = orientation(p, q, c, a);
  const bool has_positive = s1 > 0 || s2 > 0 || s3 > 0, has_negative = s1 < 0 || s2 < 0 || s3 < 0;
  if (has_positive && has_negative) return Crossing::none;  // the line passes beside the triangle
  const int sp = orientation(a, b, c, p), sq = orientation(a, b, c, q);
  if (s1 == 0 || s2 == 0 || s3 == 0) {
    // The line meets an edge or a vertex (or lies in the plane). Only a contact within the segment
    // matters: when p and q are strictly on one side of the plane, the segment cannot reach it.
    if (sp != 0 && sq != 0 && sp == sq) return Crossing::none;
    return Crossing::degenerate;
  }
  if (sp == 0) return Crossing::on_face;
  return (sp != sq && sq != 0) ? Crossing::crosses : (sq == 0 ? Crossing::degenerate : Crossing::none);
}

std::optional<bool> inside(const ShellFaces& shell, const Vec3& p) {
  if (!shell.box.contains(p)) return false;
  const SurfaceMesh& mesh = *shell.mesh;
  const Vec3 size = shell.box.hi - shell.box.lo;
  const double reach = 2.0 * (size.x + size.y + size.z) + 1.0;  // from p to beyond the box
  // Nearly axis-parallel rays: their segment's box stays thin (few candidate faces), and the slight
  // slant keeps them off the edges of grid-aligned surfaces (marching cubes, the faces of a cube's
  // centre), which pure axis rays hit exactly.
  static constexpr double slant[6][2] = {{0.0123456789, 0.00987654321}, {-0.0111111, 0.0133333},
                                         {0.0137, -0.0089},             {-0.0093, -0.0127},
                                         {0.0071, 0.0149},              {-0.0157, 0.0061}};
  for (int direction = 0; direction < 6; ++direction) {
    const int axis = direction % 3, u = (axis + 1) % 3, w = (axis + 2) % 3;
    double d[3];
    d[axis] = direction < 3 ? 1.0 : -1.0;
    d[u] = slant[direction][0];
    d[w] = slant[direction][1];
    const Vec3 q = p + reach * Vec3{d[0], d[1], d[2]};
    Box segment;
    segment.add(p);
    segment.add(q);

    int crossings = 0;
    bool is_degenerate = false;
    for (std::size_t i = 0; i < shell.faces.size() && !is_degenerate; ++i) {
      const Box& b = shell.boxes[i];
      if (b.hi.x < segment.lo.x || b.lo.x > segment.hi.x || b.hi.y < segment.lo.y || b.lo.y > segment.hi.y ||
          b.hi.z < segment.lo.z || b.lo.z > segment.hi.z)
        continue;
      const auto& t = mesh.triangles[static_cast<std::size_t>(shell.faces[i])];
      switch (segment_crosses(p, q, mesh.points[static_cast<std::size_t>(t[0])],
                              mesh.points[static_cast<std::size_t>(t[1])], mesh.points[static_cast<std::size_t>(t[2])])) {
        case Crossing::crosses: ++crossings; break;
        case Crossing::on_face: return std::nullopt;
        case Crossing::degenerate: is_degenerate = true; break;
        case Crossing::none: break;
      }
    }
    if (!is_degenerate) return crossings % 2 == 1;
  }
  return std::nullopt;
}

Vec3 corner(const SurfaceMesh& mesh, int f, int i) {
  return mesh.points[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)])];
}

Vec3 centroid(const SurfaceMesh& mesh, int f) {
  return (1.0 / 3.0) * (corner(mesh, f, 0) + corner(mesh, f, 1) + corner(mesh, f, 2));
}

double signed_volume(const SurfaceMesh& mesh, const std::vector<int>& faces) {
  if (faces.empty()) return 0;
  // Relative to a point of the shell: the sum then does not lose digits to a far origin.
  const Vec3 o = corner(mesh, faces.front(), 0);
  double six_v = 0;
  for (int f : faces) six_v += dot(corner(mesh, f, 0) - o, cross(corner(mesh, f, 1) - o, corner(mesh, f, 2) - o));
  return six_v / 6.0;
}

std::string volume_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string describe(int shell, const NestedShell& s) {
  return "shell " + std::to_string(shell) + " (faces from " + std::to_string(s.faces.front()) + ")";
}

// Whether shell `inner` lies inside shell `outer`; they are disjoint (or touch at vertices), so the
// centroid of any face of `inner` answers, unless it is degenerate for every ray.
bool is_enclosed(const SurfaceMesh& mesh, const ShellFaces& inner, const ShellFaces& outer, int inner_id, int outer_id,
                 const std::string& name) {
  for (int f : inner.faces) {
    if (const auto answer = inside(outer, centroid(mesh, f))) return *answer;
  }
  throw ProcessingError("cannot tell whether shell " + std::to_string(inner_id) + " lies inside shell " +
                        std::to_string(outer_id) + ": every test point touches it", {name});
}

// A point strictly inside the region of shell s: just inside one of its faces, checked against the
// shell and its children. Large faces first; smaller offsets when a child lies close.
std::optional<Vec3> find_seed(const SurfaceMesh& mesh, const std::vector<ShellFaces>& indexed,
                              const std::vector<NestedShell>& shells, int s) {
  const NestedShell& shell = shells[static_cast<std::size_t>(s)];
  std::vector<std::pair<double, int>> by_area;
  by_area.reserve(shell.faces.size());
  for (int f : shell.faces) {
    const double twice_area = norm(cross(corner(mesh, f, 1) - corner(mesh, f, 0), corner(mesh, f, 2) - corner(mesh, f, 0)));
    if (twice_area > 0) by_area.emplace_back(-twice_area, f);
  }
  std::sort(by_area.begin(), by_area.end());
  // Into the shell's interior: against the normal for an outer boundary, along it for a cavity.
  const double side = shell.is_cavity() ? 1.0 : -1.0;
  for (const auto& [minus_twice_area, f] : by_area) {
    const Vec3 a = corner(mesh, f, 0), b = corner(mesh, f, 1), c = corner(mesh, f, 2);
    const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
    const double height = -minus_twice_area / longest;  // the smallest altitude
    const Vec3 normal = (1.0 / -minus_twice_area) * cross(b - a, c - a);
    for (double fraction : {1e-1, 1e-2, 1e-3, 1e-4}) {
      const Vec3 p = centroid(mesh, f) + (side * fraction * height) * normal;
      const auto in_shell = inside(indexed[static_cast<std::size_t>(s)], p);
      if (!in_shell || !*in_shell) continue;
      bool is_clear = true;
      for (int child : shell.children) {
        const auto in_child = inside(indexed[static_cast<std::size_t>(child)], p);
        if (!in_child || *in_child) {
          is_clear = false;
          break;
        }
      }
      if (is_clear) return p;
    }
  }
  return std::nullopt;
}

}  // namespace

std::size_t ShellNesting::cavity_count() const {
  return static_cast<std::size_t>(std::count_if(shells.begin(), shells.end(), [](const NestedShell& s) { return s.is_cavity(); }));
}

double ShellNesting::enclosed_volume(bool with_cavities) const {
  double volume = 0;
  for (const NestedShell& s : shells)
    if (with_cavities || !s.is_cavity()) volume += s.region_volume;
  return volume;
}

std::optional<bool> is_inside_shell(const SurfaceMesh& mesh, const std::vector<int>& faces, const Vec3& point) {
  return inside(index_faces(mesh, faces), point);
}

ShellNesting nest_shells(const SurfaceMesh& mesh, const std::string& name) {
  const SurfaceTopology topology(mesh);
  const Shells components = face_shells(topology);
  ShellNesting result;
  result.shell_of_face = components.shell_of_face;
  const std::size_t n = static_cast<std::size_t>(components.count);
  result.shells.resize(n);
  for (std::size_t f = 0; f < components.shell_of_face.size(); ++f)
    result.shells[static_cast<std::size_t>(components.shell_of_face[f])].faces.push_back(static_cast<int>(f));

  std::vector<ShellFaces> indexed;
  indexed.reserve(n);
  for (auto& shell : result.shells) {
    shell.volume = signed_volume(mesh, shell.faces);
    indexed.push_back(index_faces(mesh, shell.faces));
  }

  // encloses[i] lists the shells that enclose shell i.
  std::vector<std::vector<int>> enclosers(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j || !indexed[j].box.contains(indexed[i].box)) continue;
      if (is_enclosed(mesh, indexed[i], indexed[j], static_cast<int>(i), static_cast<int>(j), name))
        enclosers[i].push_back(static_cast<int>(j));
    }
  for (std::size_t i = 0; i < n; ++i) result.shells[i].depth = static_cast<int>(enclosers[i].size());
  for (std::size_t i = 0; i < n; ++i) {
    NestedShell& shell = result.shells[i];
    // The innermost encloser is the one enclosed by all the others: the deepest.
    for (int j : enclosers[i])
      if (result.shells[static_cast<std::size_t>(j)].depth == shell.depth - 1) shell.parent = j;
    if (shell.depth > 0 && shell.parent < 0)
      throw ProcessingError("the shells enclosing " + describe(static_cast<int>(i), shell) + " do not nest", {name});
    if (shell.parent >= 0) result.shells[static_cast<std::size_t>(shell.parent)].children.push_back(static_cast<int>(i));
  }

  for (std::size_t i = 0; i < n; ++i) {
    NestedShell& shell = result.shells[i];
    if (shell.is_cavity() && shell.parent < 0)
      throw InputError(describe(static_cast<int>(i), shell) +
                       " is inside out: its normals point inward (enclosed volume " + volume_text(shell.volume) +
                       " mm^3)", {name});
    if (shell.is_cavity() && result.shells[static_cast<std::size_t>(shell.parent)].is_cavity())
      throw InputError(describe(static_cast<int>(i), shell) + " is a cavity directly inside the cavity " +
                       describe(shell.parent, result.shells[static_cast<std::size_t>(shell.parent)]) +
                       ": one of them is oriented the wrong way", {name});
    shell.region_volume = std::abs(shell.volume);
    for (int child : shell.children) shell.region_volume -= std::abs(result.shells[static_cast<std::size_t>(child)].volume);
  }

  for (std::size_t i = 0; i < n; ++i) {
    const auto seed = find_seed(mesh, indexed, result.shells, static_cast<int>(i));
    if (!seed)
      throw ProcessingError("no point found strictly inside the region of " +
                            describe(static_cast<int>(i), result.shells[i]) + ": it is too thin", {name});
    result.shells[i].seed = *seed;
  }
  return result;
}

}  // namespace core
