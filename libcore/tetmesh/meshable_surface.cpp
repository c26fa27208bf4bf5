#include "libcore/tetmesh/meshable_surface.h"

#include <cstdio>

#include "libcore/errors.h"
#include "libcore/io/log.h"

namespace core {
namespace {

constexpr std::size_t listed = 3;  // defects named per message: enough to find them, one line

std::string position(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", p.x, p.y, p.z);
  return text;
}

std::string faces_text(const std::vector<int>& faces) {
  std::string s = faces.size() == 1 ? "face " : "faces ";
  for (std::size_t i = 0; i < faces.size(); ++i)
    s += (i == 0 ? "" : (i + 1 == faces.size() ? " and " : ", ")) + std::to_string(faces[i]);
  return s;
}

// "3 boundary edges (holes): faces 4 at (..); ..." from the check's listed defects of that kind.
std::string summary(const SurfaceCheck& check, const std::string& kind, std::size_t count, const std::string& what) {
  std::string s = std::to_string(count) + " " + what;
  std::size_t n = 0;
  for (const SurfaceDefect& d : check.defects) {
    if (d.kind != kind || n == listed) continue;
    s += (n == 0 ? ": " : "; ") + faces_text(d.faces) + " at " + position(d.position);
    ++n;
  }
  if (count > n && n > 0) s += "; ...";
  return s;
}

}  // namespace

SurfaceCheck require_meshable_surface(const SurfaceMesh& mesh, const std::string& name, int threads) {
  if (mesh.triangles.empty()) throw InputError("surface has no triangles", {name});
  SurfaceCheckOptions options;
  options.max_listed = listed;
  options.threads = threads;
  // Misoriented shells (by nesting parity) are not judged here: a shell inside an outward shell
  // may be outward too, bounding a second region (nest_shells decides what each shell bounds).
  const SurfaceCheck check = check_surface(mesh, options);
  if (check.boundary_edges > 0)
    throw InputError("surface is not closed: " + summary(check, "boundary edge", check.boundary_edges, "boundary edges"),
                     {name});
  if (check.non_manifold_edges > 0)
    throw InputError("surface is not manifold: " + summary(check, "non-manifold edge", check.non_manifold_edges,
                                                           "edges with more than two faces"),
                     {name});
  if (check.inconsistent_edges > 0)
    throw InputError("faces are not consistently oriented: " +
                         summary(check, "inconsistent edge", check.inconsistent_edges, "edges whose two faces run the same way"),
                     {name});
  if (check.self_intersecting_pairs > 0)
    throw ProcessingError("surface intersects itself: " + summary(check, "self-intersection", check.self_intersecting_pairs,
                                                                  "pairs of faces intersect"),
                          {name});
  if (check.degenerate_triangles > 0)
    log::warn(std::to_string(check.degenerate_triangles) + " triangles have zero area (" + name + ")");
  return check;
}

}  // namespace core
