// The reference for bench/surfcheck: CGAL's own PMP::self_intersections and does_self_intersect on a
// Surface_mesh made of the same PLY, timed beside our find_self_intersections (soup, exact predicates)
// and the topology part of check_surface. Prints one JSON object.
//
// usage: surfcheck_bench SURFACE.ply [THREADS]

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "formats/mesh_io.h"
#include "libcore/surface/self_intersections.h"
#include "libcore/surface/surface_check.h"
#include "libcore/surface/topology.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

template <class F>
double seconds(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: surfcheck_bench SURFACE.ply [THREADS]\n");
    return 1;
  }
  const int threads = argc > 2 ? std::stoi(argv[2]) : 1;
  const core::SurfaceMesh surface = formats::read_surface(argv[1]);

  std::size_t edges = 0;
  const double topology_s = seconds([&] { edges = core::SurfaceTopology(surface).n_edges(); });
  core::SurfaceCheckOptions no_si;
  no_si.find_self_intersections = false;
  const double check_s = seconds([&] { core::check_surface(surface, no_si); });
  std::size_t ours = 0;
  const double ours_s = seconds([&] { ours = core::find_self_intersections(surface).size(); });
  core::SelfIntersectionOptions threaded;
  threaded.threads = threads;
  std::size_t ours_threaded = 0;
  const double ours_threaded_s = seconds([&] { ours_threaded = core::find_self_intersections(surface, threaded).size(); });

  Mesh mesh;
  const double convert_s = seconds([&] {
    std::vector<Kernel::Point_3> points;
    for (const auto& p : surface.points) points.emplace_back(p.x, p.y, p.z);
    std::vector<std::vector<std::size_t>> polygons;
    for (const auto& t : surface.triangles)
      polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  });
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  const double cgal_s = seconds([&] { PMP::self_intersections(faces(mesh), mesh, std::back_inserter(pairs)); });
  bool does = false;
  const double does_s = seconds([&] { does = PMP::does_self_intersect(mesh); });

  std::printf(
      "{\"triangles\": %zu, \"edges\": %zu, \"topology_s\": %.4f, \"check_without_si_s\": %.4f, "
      "\"ours_si_s\": %.4f, \"ours_pairs\": %zu, \"ours_si_threads\": %d, \"ours_si_threaded_s\": %.4f, "
      "\"ours_threaded_pairs\": %zu, \"cgal_convert_s\": %.4f, \"cgal_si_s\": %.4f, \"cgal_pairs\": %zu, "
      "\"cgal_does_s\": %.4f, \"cgal_does\": %s}\n",
      surface.triangles.size(), edges, topology_s, check_s, ours_s, ours, threads, ours_threaded_s, ours_threaded,
      convert_s, cgal_s, pairs.size(), does_s, does ? "true" : "false");
  return 0;
}
