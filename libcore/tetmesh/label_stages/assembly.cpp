// The best try as the result's mesh and boundary surface, with labels instead of subdomains.

#include "libcore/tetmesh/label_stages/assembly.h"

#include <utility>

namespace core::label_stages {

void assemble(BestTry& best, const Selection& s, LabelMeshResult& result) {
  TetMesh& mesh = result.mesh;
  mesh = TetMesh{};
  result.boundary = SurfaceMesh{};
  mesh.points = std::move(best.world.points);
  mesh.tets = std::move(best.world.tets);
  mesh.n_tet_attributes = 1;
  mesh.tet_attributes.reserve(mesh.tets.size());
  for (const int sub : best.mesh.tet_subdomain)
    mesh.tet_attributes.push_back(s.label_of[static_cast<std::size_t>(sub)]);
  // Boundary: outward from the larger label of the two sides; faces into the mesh for TetGen's .face.
  SurfaceMesh& surface = result.boundary;
  std::vector<int> surface_index(mesh.points.size(), -1);
  for (std::size_t f = 0; f < best.mesh.facets.size(); ++f) {
    std::array<int, 3> t = best.mesh.facets[f];
    std::int32_t inner = s.label_of[static_cast<std::size_t>(best.mesh.facet_inner[f])];
    std::int32_t outer = s.label_of[static_cast<std::size_t>(best.mesh.facet_outer[f])];
    bool is_flipped = best.world.is_mirrored;
    if (best.mesh.facet_outer[f] != 0 && outer > inner) std::swap(inner, outer), is_flipped = !is_flipped;
    if (is_flipped) std::swap(t[1], t[2]);
    mesh.faces.push_back({t[0], t[2], t[1]});  // TetGen's: normal into the region
    mesh.face_marker.push_back(inner);
    for (int& v : t) {
      int& index = surface_index[static_cast<std::size_t>(v)];
      if (index < 0) {
        index = static_cast<int>(surface.points.size());
        surface.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
      }
      v = index;
    }
    surface.triangles.push_back(t);
    surface.region.push_back(inner);
    surface.region2.push_back(outer);
  }
}

}  // namespace core::label_stages
