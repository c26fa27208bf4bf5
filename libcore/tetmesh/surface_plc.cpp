#include "libcore/tetmesh/surface_plc.h"

namespace core {

SurfacePlc surface_to_plc(const SurfaceMesh& mesh, const ShellNesting& nesting, const SurfacePlcOptions& options) {
  SurfacePlc result;
  Plc& plc = result.plc;
  plc.points = mesh.points;
  plc.has_facet_markers = mesh.has_region();
  plc.facets.resize(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    plc.facets[f].polygons = {{t[0], t[1], t[2]}};
    if (mesh.has_region()) plc.facets[f].marker = mesh.region[f];
  }
  for (std::size_t s = 0; s < nesting.shells.size(); ++s) {
    const NestedShell& shell = nesting.shells[s];
    if (shell.is_cavity() && !options.fill_cavities) {
      plc.holes.push_back(shell.seed);
    } else if (options.with_regions) {
      PlcRegion region;
      region.seed = shell.seed;
      region.attribute = static_cast<double>(plc.regions.size() + 1);
      plc.regions.push_back(region);
      result.region_shell.push_back(static_cast<int>(s));
      result.region_volume.push_back(shell.region_volume);
    }
  }
  return result;
}

std::optional<SurfaceMesh> plc_as_surface(const Plc& plc) {
  SurfaceMesh mesh;
  mesh.points = plc.points;
  mesh.triangles.reserve(plc.facets.size());
  for (const PlcFacet& facet : plc.facets) {
    if (facet.polygons.size() != 1 || facet.polygons[0].size() != 3 || !facet.holes.empty()) return std::nullopt;
    const auto& p = facet.polygons[0];
    mesh.triangles.push_back({p[0], p[1], p[2]});
    if (plc.has_facet_markers) mesh.region.push_back(facet.marker);
  }
  return mesh;
}

}  // namespace core
