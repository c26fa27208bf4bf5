#include "libcore/surface/decimate.h"

#include <cmath>
#include <memory>

#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/surface/decimation_methods.h"
#include "libcore/surface/topology.h"

namespace core {
namespace {

void check_params(const DecimateParams& p) {
  if (!(p.reduction >= 0 && p.reduction < 1)) {
    throw UsageError("reduction must be in [0, 1), got " + std::to_string(p.reduction));
  }
  if (!(p.max_error > 0)) throw UsageError("max error must be positive, got " + std::to_string(p.max_error));
  for (double angle : {p.feature_angle, p.split_angle, p.max_normal_change}) {
    if (!(angle >= 0 && angle <= 180))
      throw UsageError("angles must be in [0, 180] degrees, got " + std::to_string(angle));
  }
  if (!(p.min_split_aspect >= 0) || !(p.min_face_quality >= 0 && p.min_face_quality <= 1)) {
    throw UsageError("split aspect and face quality limits must be in [0, 1]");
  }
  if (p.max_vertex_degree < 3) throw UsageError("the vertex degree limit must be at least 3");
}

void check_mesh(const SurfaceMesh& mesh) {
  if (mesh.triangles.empty()) throw InputError("surface has no triangles");
  const int n = static_cast<int>(mesh.points.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int v : mesh.triangles[f]) {
      if (v < 0 || v >= n)
        throw InputError("face " + std::to_string(f) + " refers to missing vertex " + std::to_string(v));
    }
  }
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (!is_finite(mesh.points[v]))
      throw InputError("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
  }
}

std::string describe(const SurfaceTopologySummary& t) {
  return "genus " + std::to_string(t.genus) + ", " + std::to_string(t.shells) + " shells, euler " +
         std::to_string(t.euler_characteristic) + ", " + std::to_string(t.boundary_loops) + " boundary loops (" +
         std::to_string(t.boundary_edges) + " edges), " + std::to_string(t.non_manifold_edges) + " non-manifold edges";
}

}  // namespace

DecimateMethod decimate_method_from_string(const std::string& name) {
  if (name == "quadric") return DecimateMethod::quadric;
  if (name == "pro") return DecimateMethod::pro;
  throw UsageError("unknown decimation method '" + name + "' (quadric or pro)");
}

std::string to_string(DecimateMethod method) { return method == DecimateMethod::quadric ? "quadric" : "pro"; }

SurfaceTopologySummary summarize_topology(const SurfaceMesh& mesh) {
  const SurfaceTopology topology(mesh);
  const Shells shells = face_shells(topology);
  SurfaceTopologySummary s;
  s.euler_characteristic = euler_characteristic(topology);
  s.shells = shells.count;
  int genus = 0;
  for (const ShellTopology& shell : shell_topology(topology, shells)) {
    s.boundary_edges += shell.boundary_edges;
    s.boundary_loops += shell.boundary_loops;
    s.non_manifold_edges += shell.non_manifold_edges;
    genus = (genus < 0 || shell.genus < 0) ? -1 : genus + shell.genus;
  }
  s.genus = genus;
  return s;
}

DecimateResult decimate(SurfaceMesh& mesh, const DecimateParams& params, Progress progress) {
  check_params(params);
  check_mesh(mesh);

  DecimateResult result;
  result.method = params.method;
  result.faces_in = mesh.n_triangles();
  result.topology_in = summarize_topology(mesh);
  {
    std::vector<char> used(mesh.points.size(), 0);
    for (const auto& t : mesh.triangles)
      used[static_cast<std::size_t>(t[0])] = used[static_cast<std::size_t>(t[1])] =
          used[static_cast<std::size_t>(t[2])] = 1;
    for (char u : used) result.vertices_in += static_cast<std::size_t>(u);
  }
  const double n = static_cast<double>(result.faces_in);
  std::size_t target = 0;
  if (params.target_faces > 0) {
    target = params.target_faces;
    result.reduction_asked = target >= result.faces_in ? 0.0 : 1.0 - static_cast<double>(target) / n;
  } else {
    // vtkDecimatePro stops once removed / input >= the reduction asked.
    const double removed = std::ceil(params.reduction * n - 1e-9 * n);
    target = result.faces_in - static_cast<std::size_t>(std::max(0.0, removed));
    result.reduction_asked = params.reduction;
  }

  decimation::Mesh work(mesh);
  for (std::size_t v = 0; v < params.locked.size() && v < mesh.points.size(); ++v)
    if (params.locked[v]) work.lock(static_cast<int>(v));
  std::unique_ptr<decimation::ErrorBound> bound;
  if (std::isfinite(params.max_error)) bound = std::make_unique<decimation::ErrorBound>(mesh, params.max_error);
  const decimation::MethodStats stats = params.method == DecimateMethod::quadric
                                            ? decimation::decimate_quadric(work, target, params, bound.get(), progress)
                                            : decimation::decimate_pro(work, target, params, bound.get(), progress);
  mesh = work.to_surface(mesh);

  result.faces_out = mesh.n_triangles();
  result.vertices_out = mesh.n_vertices();
  result.reduction_achieved = 1.0 - static_cast<double>(result.faces_out) / n;
  result.operations = stats.operations;
  result.refused_by_error = stats.refused_by_error;
  result.vertex_splits = stats.vertex_splits;
  result.junction_removals = stats.junction_removals;
  result.topology_out = summarize_topology(mesh);
  if (!result.is_topology_preserved()) {
    const std::string change =
        "topology changed from " + describe(result.topology_in) + " to " + describe(result.topology_out);
    if (params.preserve_topology) throw ProcessingError("decimation did not preserve the topology: " + change);
    log::warn(change);
  }
  return result;
}

}  // namespace core
