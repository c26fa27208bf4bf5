#include "libcore/surface/edge_length.h"

namespace core {

double mean_edge_length(const SurfaceMesh& mesh) {
  double sum = 0;
  for (const auto& t : mesh.triangles)
    for (std::size_t i = 0; i < 3; ++i)
      sum += norm(mesh.points[static_cast<std::size_t>(t[i])] - mesh.points[static_cast<std::size_t>(t[(i + 1) % 3])]);
  return mesh.triangles.empty() ? 0 : sum / (3.0 * static_cast<double>(mesh.triangles.size()));
}

}  // namespace core
