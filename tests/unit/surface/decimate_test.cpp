#include "libcore/surface/decimate.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "formats/ply.h"
#include "libcore/errors.h"
#include "libcore/surface/hausdorff.h"
#include "libcore/surface/self_intersections.h"
#include "libcore/surface/topology.h"
#include "tests/support/test_support.h"
#include "tests/unit/surface/decimation_shapes.h"
#include "tests/unit/surface/test_surfaces.h"

namespace {

using core::DecimateMethod;
using core::DecimateParams;
using core::SurfaceMesh;
using core::Vec3;
constexpr double pi = 3.14159265358979323846;

DecimateParams params_for(DecimateMethod method, double reduction) {
  DecimateParams p;
  p.method = method;
  p.reduction = reduction;
  return p;
}

// CGAL's exact-predicate self-intersection test, on the surface as a halfedge mesh.
bool does_self_intersect(const SurfaceMesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Surface_mesh<K::Point_3> sm;
  std::vector<CGAL::Surface_mesh<K::Point_3>::Vertex_index> v;
  for (const Vec3& p : mesh.points) v.push_back(sm.add_vertex(K::Point_3(p.x, p.y, p.z)));
  for (const auto& t : mesh.triangles) {
    const auto f = sm.add_face(v[static_cast<std::size_t>(t[0])], v[static_cast<std::size_t>(t[1])],
                               v[static_cast<std::size_t>(t[2])]);
    if (f == CGAL::Surface_mesh<K::Point_3>::null_face()) {
      ADD_FAILURE() << "the decimated surface is not a manifold halfedge mesh";
      return true;
    }
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

std::set<std::tuple<double, double, double>> positions(const SurfaceMesh& mesh) {
  std::set<std::tuple<double, double, double>> out;
  for (const Vec3& p : mesh.points) out.insert({p.x, p.y, p.z});
  return out;
}

std::set<std::tuple<double, double, double>> boundary_positions(const SurfaceMesh& mesh) {
  const core::SurfaceTopology topology(mesh);
  std::set<std::tuple<double, double, double>> out;
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    if (topology.is_boundary_vertex(v)) {
      const Vec3 p = mesh.points[static_cast<std::size_t>(v)];
      out.insert({p.x, p.y, p.z});
    }
  }
  return out;
}

double total_area(const SurfaceMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    a += 0.5 *
         core::norm(core::cross(m.points[static_cast<std::size_t>(t[1])] - m.points[static_cast<std::size_t>(t[0])],
                                m.points[static_cast<std::size_t>(t[2])] - m.points[static_cast<std::size_t>(t[0])]));
  }
  return a;
}

// --- Topology summaries of known shapes ---------------------------------------------------------

TEST(DecimateTopology, SummarizesKnownShapes) {
  const auto sphere = core::summarize_topology(test::geodesic_sphere(5, 1.0));
  EXPECT_EQ(sphere.euler_characteristic, 2);
  EXPECT_EQ(sphere.genus, 0);
  EXPECT_EQ(sphere.shells, 1);
  EXPECT_EQ(sphere.boundary_edges, 0u);
  const auto tunnel = core::summarize_topology(test::block_with_tunnel(2));
  EXPECT_EQ(tunnel.euler_characteristic, 0);
  EXPECT_EQ(tunnel.genus, 1);
  const auto patch = core::summarize_topology(test::wavy_patch(10, 5.0, 1.0));
  EXPECT_EQ(patch.euler_characteristic, 1);
  EXPECT_EQ(patch.genus, 0);
  EXPECT_EQ(patch.boundary_edges, 40u);
  EXPECT_EQ(test::geodesic_sphere(71, 1.0).n_triangles(), 100820u);
}

// --- Hand-built cases with exact answers --------------------------------------------------------

// A flat regular hexagon fan: the centre has error 0 and goes first; its hole becomes 4 triangles
// that tile the hexagon exactly.
TEST(DecimatePro, RemovesTheCentreOfAFlatFan) {
  SurfaceMesh fan;
  fan.points.push_back({0, 0, 0});
  for (int i = 0; i < 6; ++i) fan.points.push_back({std::cos(i * pi / 3), std::sin(i * pi / 3), 0});
  for (int i = 0; i < 6; ++i) fan.triangles.push_back({0, 1 + i, 1 + (i + 1) % 6});
  DecimateParams p = params_for(DecimateMethod::pro, 0.0);
  p.target_faces = 4;
  p.boundary_vertex_deletion = false;
  const auto result = core::decimate(fan, p);
  EXPECT_EQ(result.faces_out, 4u);
  EXPECT_EQ(fan.n_vertices(), 6u);
  EXPECT_EQ(positions(fan).count({0.0, 0.0, 0.0}), 0u);
  EXPECT_NEAR(total_area(fan), 1.5 * std::sqrt(3.0), 1e-12);
  for (const auto& t : fan.triangles) {
    const Vec3 n = core::cross(fan.points[static_cast<std::size_t>(t[1])] - fan.points[static_cast<std::size_t>(t[0])],
                               fan.points[static_cast<std::size_t>(t[2])] - fan.points[static_cast<std::size_t>(t[0])]);
    EXPECT_GT(n.z, 0) << "a new face is flipped";
  }
}

// Two raised vertices in a flat grid: the one nearer its average plane is removed first.
TEST(DecimatePro, RemovesTheVertexNearestItsPlaneFirst) {
  SurfaceMesh grid = test::square(0, 0, 4, 4);
  const std::size_t low = 6, high = 18;  // interior vertices (1, 1) and (3, 3)
  grid.points[low].z = 0.1;
  grid.points[high].z = 0.3;
  // Every other interior vertex is flat (error 0) and goes before both; then `low`, then `high`.
  DecimateParams p = params_for(DecimateMethod::pro, 0.0);
  p.boundary_vertex_deletion = false;
  p.feature_angle = 90;
  SurfaceMesh once = grid;
  p.target_faces = grid.n_triangles() - 2 * 8;  // the 7 flat interior vertices and one more
  core::decimate(once, p);
  EXPECT_EQ(positions(once).count({1.0, 1.0, 0.1}), 0u);
  EXPECT_EQ(positions(once).count({3.0, 3.0, 0.3}), 1u);
}

// Quadrics of three planes meet in a point: decimating a finely cut cube down to 12 triangles keeps
// its 8 corners and every vertex on its faces (GH's optimum is exact here, up to rounding).
TEST(DecimateQuadric, KeepsTheCornersOfACube) {
  SurfaceMesh cube = test::voxel_surface({{0, 0, 0}}, 8);
  DecimateParams p = params_for(DecimateMethod::quadric, 0.0);
  p.target_faces = 12;
  const auto result = core::decimate(cube, p);
  EXPECT_EQ(result.faces_out, 12u);
  EXPECT_TRUE(result.is_topology_preserved());
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0}) {
        double nearest = INFINITY;
        for (const Vec3& q : cube.points) nearest = std::min(nearest, core::norm(q - Vec3{x, y, z}));
        EXPECT_LT(nearest, 1e-9) << "corner " << x << " " << y << " " << z;  // up to the 3x3 solve's rounding
      }
  for (const Vec3& q : cube.points) {
    const double on_face = std::min(
        {std::abs(q.x), std::abs(q.x - 1), std::abs(q.y), std::abs(q.y - 1), std::abs(q.z), std::abs(q.z - 1)});
    EXPECT_LT(on_face, 1e-9);
  }
  EXPECT_FALSE(does_self_intersect(cube));
}

// --- The 100k-triangle sphere to 10% ------------------------------------------------------------

class DecimateSphereTo10Percent : public ::testing::TestWithParam<DecimateMethod> {};

TEST_P(DecimateSphereTo10Percent, MeetsTheTargetAndKeepsTheSurface) {
  SurfaceMesh sphere = test::geodesic_sphere(71, 50.0);
  const std::size_t faces_in = sphere.n_triangles();
  const double target = static_cast<double>(faces_in) * 0.1;
  DecimateParams p = params_for(GetParam(), 0.9);
  p.preserve_topology = true;
  const auto result = core::decimate(sphere, p);
  std::printf("%s: %zu -> %zu triangles, reduction %.4f\n", core::to_string(GetParam()).c_str(), faces_in,
              result.faces_out, result.reduction_achieved);
  if (GetParam() == DecimateMethod::quadric) {
    EXPECT_LE(std::abs(static_cast<double>(result.faces_out) - target), 0.01 * target);
  } else {
    EXPECT_GE(result.reduction_achieved, 0.85);  // reported, not promised: pro may stall
  }
  EXPECT_EQ(result.topology_out.euler_characteristic, 2);
  EXPECT_EQ(result.topology_out.shells, 1);
  EXPECT_EQ(result.topology_out.boundary_edges, 0u);
  EXPECT_EQ(result.topology_out.non_manifold_edges, 0u);
  EXPECT_EQ(sphere.n_triangles(), result.faces_out);
  EXPECT_FALSE(does_self_intersect(sphere));
  double worst = 0;
  for (const Vec3& q : sphere.points) worst = std::max(worst, std::abs(core::norm(q) - 50.0));
  EXPECT_LT(worst, 0.1) << "vertices left the sphere";
  // Outward orientation kept: the enclosed volume stays positive and near the sphere's.
  double volume = 0;
  for (const auto& t : sphere.triangles) {
    volume += core::dot(sphere.points[static_cast<std::size_t>(t[0])],
                        core::cross(sphere.points[static_cast<std::size_t>(t[1])],
                                    sphere.points[static_cast<std::size_t>(t[2])])) /
              6;
  }
  EXPECT_NEAR(volume, 4.0 / 3.0 * pi * 125000.0, 0.01 * 4.0 / 3.0 * pi * 125000.0);
}

INSTANTIATE_TEST_SUITE_P(Methods, DecimateSphereTo10Percent,
                         ::testing::Values(DecimateMethod::quadric, DecimateMethod::pro),
                         [](const auto& method) { return core::to_string(method.param); });

// --- Topology ------------------------------------------------------------------------------------

TEST(DecimatePro, KeepsGenusOneOfABlockWithATunnel) {
  SurfaceMesh block = test::block_with_tunnel(4);
  const std::size_t faces_in = block.n_triangles();
  DecimateParams p = params_for(DecimateMethod::pro, 0.9);
  p.preserve_topology = true;
  const auto result = core::decimate(block, p);
  std::printf("pro on the block with a tunnel: %zu -> %zu triangles\n", faces_in, result.faces_out);
  EXPECT_EQ(result.topology_out.genus, 1);
  EXPECT_EQ(result.topology_out.shells, 1);
  EXPECT_EQ(result.topology_out.euler_characteristic, 0);
  EXPECT_GT(result.reduction_achieved, 0.5);  // its faces are flat: most vertices can go
  EXPECT_FALSE(does_self_intersect(block));
  // Vertex removal never moves a vertex, and the 32 corners of the block are corners (kept).
  const auto before = positions(test::block_with_tunnel(4));
  for (const Vec3& q : block.points) EXPECT_EQ(before.count({q.x, q.y, q.z}), 1u);
  const auto after = positions(block);
  for (double x : {0.0, 2.0, 4.0, 6.0})
    for (double y : {0.0, 2.0, 4.0, 6.0})
      for (double z : {0.0, 2.0}) {
        const bool is_corner = (x == 0 || x == 6 || y == 0 || y == 6) ? ((x == 0 || x == 6) && (y == 0 || y == 6))
                                                                      : ((x == 2 || x == 4) && (y == 2 || y == 4));
        if (is_corner) {
          EXPECT_EQ(after.count({x, y, z}), 1u) << x << " " << y << " " << z;
        }
      }
}

// Voxel faces cut once: every vertex is a corner or on a cube edge, so pro with PreserveTopology
// stalls (as the thesis saw vtkDecimatePro do); without it the mesh is split and decimation goes on,
// opening cracks that the result reports.
TEST(DecimatePro, SplitsTheMeshOnlyWithoutPreserveTopology) {
  const SurfaceMesh block = test::block_with_tunnel(1);
  SurfaceMesh kept = block, split = block;
  DecimateParams p = params_for(DecimateMethod::pro, 0.98);
  p.preserve_topology = true;
  const auto preserved = core::decimate(kept, p);
  p.preserve_topology = false;
  const auto opened = core::decimate(split, p);
  std::printf("block with a tunnel, unit faces: preserve topology %.3f, with splitting %.3f (%zu splits)\n",
              preserved.reduction_achieved, opened.reduction_achieved, opened.vertex_splits);
  EXPECT_EQ(preserved.vertex_splits, 0u);
  EXPECT_TRUE(preserved.is_topology_preserved());
  EXPECT_LT(preserved.reduction_achieved, 0.9);
  EXPECT_GT(opened.vertex_splits, 0u);
  EXPECT_GT(opened.reduction_achieved, preserved.reduction_achieved + 0.03);
  EXPECT_GT(opened.topology_out.boundary_edges, 0u);
  EXPECT_FALSE(opened.is_topology_preserved());
  // preserve_topology with a topology change would throw; without, it is reported (warned).
}

TEST(DecimateQuadric, KeepsGenusOneOfABlockWithATunnel) {
  SurfaceMesh block = test::block_with_tunnel(4);
  DecimateParams p = params_for(DecimateMethod::quadric, 0.9);
  p.preserve_topology = true;
  const auto result = core::decimate(block, p);
  EXPECT_EQ(result.topology_out.genus, 1);
  EXPECT_EQ(result.topology_out.shells, 1);
  EXPECT_FALSE(does_self_intersect(block));
}

TEST(DecimatePro, BoundaryVerticesStayOnTheBoundary) {
  const SurfaceMesh patch = test::wavy_patch(40, 10.0, 1.0);
  SurfaceMesh out = patch;
  const auto result = core::decimate(out, params_for(DecimateMethod::pro, 0.8));
  EXPECT_GT(result.reduction_achieved, 0.5);
  EXPECT_EQ(result.topology_out.shells, 1);
  EXPECT_EQ(result.topology_out.euler_characteristic, 1);
  const auto in_all = positions(patch), in_rim = boundary_positions(patch), out_rim = boundary_positions(out);
  std::size_t rim_kept = 0;
  for (const Vec3& q : out.points) {
    const std::tuple<double, double, double> key{q.x, q.y, q.z};
    ASSERT_EQ(in_all.count(key), 1u) << "pro moved a vertex";
    // On the rim after exactly when on the rim before.
    EXPECT_EQ(out_rim.count(key), in_rim.count(key)) << q.x << " " << q.y << " " << q.z;
    rim_kept += in_rim.count(key);
  }
  EXPECT_LT(rim_kept, in_rim.size()) << "boundary vertices on straight stretches should go";
  // The rim is the square's: every output boundary vertex has x or y at 0 or 10.
  for (const auto& [x, y, z] : out_rim) EXPECT_TRUE(x == 0 || x == 10 || y == 0 || y == 10);
}

// --- The max_error bound, judged by brute force ---------------------------------------------------

class DecimateMaxError : public ::testing::TestWithParam<DecimateMethod> {};

TEST_P(DecimateMaxError, BoundsTheSymmetricHausdorffDistance) {
  const SurfaceMesh input = test::bumpy(test::icosphere(3, 10.0), 0.8);
  const double bound = 0.25;
  SurfaceMesh bounded = input, free = input;
  DecimateParams p = params_for(GetParam(), 0.95);
  const auto unbounded_result = core::decimate(free, p);
  p.max_error = bound;
  const auto result = core::decimate(bounded, p);
  const double error = test::reference_hausdorff(input, bounded, 4);
  const double free_error = test::reference_hausdorff(input, free, 4);
  std::printf(
      "%s, max error %.3g: %zu -> %zu triangles (unbounded: %zu), brute-force Hausdorff %.4f (unbounded %.4f)\n",
      core::to_string(GetParam()).c_str(), bound, result.faces_in, result.faces_out, unbounded_result.faces_out, error,
      free_error);
  EXPECT_LE(error, bound * (1 + 1e-9));
  EXPECT_GT(free_error, bound) << "the case does not exercise the bound";
  EXPECT_GT(result.reduction_achieved, 0.3) << "the bound should still let decimation work";
  EXPECT_GT(result.refused_by_error, 0u);
}

INSTANTIATE_TEST_SUITE_P(Methods, DecimateMaxError, ::testing::Values(DecimateMethod::quadric, DecimateMethod::pro),
                         [](const auto& method) { return core::to_string(method.param); });

// --- Determinism and bad input --------------------------------------------------------------------

TEST(Decimate, GivesTheSameResultTwice) {
  for (DecimateMethod method : {DecimateMethod::quadric, DecimateMethod::pro}) {
    SurfaceMesh a = test::bumpy(test::icosphere(4, 10.0), 0.5), b = a;
    DecimateParams p = params_for(method, 0.8);
    p.max_error = 0.4;
    core::decimate(a, p);
    core::decimate(b, p);
    EXPECT_EQ(a.triangles, b.triangles);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  }
}

TEST(Decimate, TargetFacesIsMetExactlyOnAClosedSurface) {
  SurfaceMesh sphere = test::icosphere(4, 10.0);  // 5120 faces; each collapse removes two
  DecimateParams p = params_for(DecimateMethod::quadric, 0.0);
  p.target_faces = 1000;
  const auto result = core::decimate(sphere, p);
  EXPECT_EQ(result.faces_out, 1000u);
  EXPECT_NEAR(result.reduction_asked, 1 - 1000.0 / 5120.0, 1e-15);
  EXPECT_NEAR(result.reduction_achieved, 1 - 1000.0 / 5120.0, 1e-15);
}

TEST(Decimate, RejectsBadParametersAndInput) {
  SurfaceMesh sphere = test::icosphere(1, 1.0);
  EXPECT_THROW(core::decimate(sphere, params_for(DecimateMethod::quadric, 1.0)), core::UsageError);
  EXPECT_THROW(core::decimate(sphere, params_for(DecimateMethod::pro, -0.1)), core::UsageError);
  DecimateParams p = params_for(DecimateMethod::quadric, 0.5);
  p.max_error = 0;
  EXPECT_THROW(core::decimate(sphere, p), core::UsageError);
  SurfaceMesh empty;
  EXPECT_THROW(core::decimate(empty, params_for(DecimateMethod::quadric, 0.5)), core::InputError);
  SurfaceMesh nan = sphere;
  nan.points[3].y = std::nan("");
  EXPECT_THROW(core::decimate(nan, params_for(DecimateMethod::pro, 0.5)), core::InputError);
  SurfaceMesh bad_index = sphere;
  bad_index.triangles[0][1] = 1000;
  EXPECT_THROW(core::decimate(bad_index, params_for(DecimateMethod::pro, 0.5)), core::InputError);
  EXPECT_THROW(core::decimate_method_from_string("fast"), core::UsageError);
}

// Regions: a vertex between two regions never moves, and faces keep their region.
TEST(Decimate, KeepsRegionInterfaces) {
  for (DecimateMethod method : {DecimateMethod::quadric, DecimateMethod::pro}) {
    SurfaceMesh sphere = test::icosphere(4, 10.0);
    std::set<std::tuple<double, double, double>> interface;
    for (std::size_t f = 0; f < sphere.n_triangles(); ++f) {
      double z = 0;
      for (int v : sphere.triangles[f]) z += sphere.points[static_cast<std::size_t>(v)].z;
      sphere.region.push_back(z > 0 ? 1 : 2);
    }
    const core::SurfaceTopology topology(sphere);
    for (int v = 0; v < static_cast<int>(sphere.n_vertices()); ++v) {
      std::set<int> labels;
      for (int f : topology.vertex_faces(v)) labels.insert(sphere.region[static_cast<std::size_t>(f)]);
      const Vec3 q = sphere.points[static_cast<std::size_t>(v)];
      if (labels.size() > 1) interface.insert({q.x, q.y, q.z});
    }
    core::decimate(sphere, params_for(method, 0.8));
    ASSERT_EQ(sphere.region.size(), sphere.n_triangles());
    const auto kept = positions(sphere);
    for (const auto& p : interface) EXPECT_EQ(kept.count(p), 1u) << core::to_string(method);
  }
}

// --- Against VTK: vtkDecimatePro (PreserveTopology on) and vtkQuadricDecimation ---------------------

struct VtkRun {
  double reduction = 0;
  std::string output;
};

// Marching-cubes surfaces as the thesis made them: a synthetic blob, and the frog's spleen when the
// shared data is there.
TEST(DecimateVtk, ReachesAtLeastVtkDecimateProReduction) {
  REQUIRE_PYTHON_MODULE("vtk");
  test::TempDir dir;
  const std::string frog = std::string(MEDMESH_SOURCE_DIR) + "/../shared/data/frog/frogtissue.mhd";
  const std::string script = R"PY(
import json, sys, vtk
out, frog = sys.argv[1], sys.argv[2]
def contour(image, value):
    c = vtk.vtkContourFilter(); c.SetInputData(image); c.SetValue(0, value); c.ComputeNormalsOff()
    c.ComputeScalarsOff(); c.ComputeGradientsOff(); c.Update()
    t = vtk.vtkTriangleFilter(); t.SetInputData(c.GetOutput()); t.Update()
    return t.GetOutput()
surfaces = {}
q = vtk.vtkQuadric(); q.SetCoefficients(0.5, 1, 0.2, 0, 0.1, 0, 0, 0.2, 0, 0)
s = vtk.vtkSampleFunction(); s.SetImplicitFunction(q); s.SetSampleDimensions(60, 60, 60); s.ComputeNormalsOff(); s.Update()
surfaces["blob"] = contour(s.GetOutput(), 0.5)
import os
if os.path.exists(frog):
    r = vtk.vtkMetaImageReader(); r.SetFileName(frog); r.Update()
    th = vtk.vtkImageThreshold(); th.SetInputData(r.GetOutput()); th.ThresholdBetween(14, 14)
    th.SetInValue(255); th.SetOutValue(0); th.Update()
    surfaces["spleen"] = contour(th.GetOutput(), 127.5)
result = {}
for name, pd in surfaces.items():
    w = vtk.vtkPLYWriter(); w.SetFileName(out + "/" + name + ".ply"); w.SetInputData(pd); w.Write()
    for reduction in (0.6, 0.9):
        for kind in ("pro", "quadric"):
            f = vtk.vtkDecimatePro() if kind == "pro" else vtk.vtkQuadricDecimation()
            f.SetInputData(pd); f.SetTargetReduction(reduction)
            if kind == "pro": f.PreserveTopologyOn()
            f.Update()
            o = f.GetOutput()
            path = "%s/%s_%s_%g.ply" % (out, name, kind, reduction)
            w = vtk.vtkPLYWriter(); w.SetFileName(path); w.SetInputData(o); w.Write()
            result["%s %s %g" % (name, kind, reduction)] = [1 - o.GetNumberOfPolys() / pd.GetNumberOfPolys(), path]
print(json.dumps(result))
)PY";
  test::write_file(dir.file("vtk_reference.py"), script);
  const auto run =
      test::run(std::string(test::python) + " " + dir.file("vtk_reference.py") + " " + dir.path() + " " + frog);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto vtk = nlohmann::json::parse(run.out);

  std::printf(
      "| surface | reduction asked | method | VTK reduction | VTK Hausdorff max | ours reduction | ours Hausdorff max "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::string name : {"blob", "spleen"}) {
    if (!test::file_exists(dir.file(name + ".ply"))) continue;
    const SurfaceMesh input = formats::read_ply_file(dir.file(name + ".ply"));
    for (double reduction : {0.6, 0.9}) {
      for (DecimateMethod method : {DecimateMethod::pro, DecimateMethod::quadric}) {
        std::ostringstream key;
        key << name << " " << core::to_string(method) << " " << reduction;
        const auto& theirs = vtk.at(key.str());
        SurfaceMesh ours = input;
        DecimateParams p = params_for(method, reduction);
        p.preserve_topology = true;
        const auto result = core::decimate(ours, p);
        const SurfaceMesh vtk_out = formats::read_ply_file(theirs[1].get<std::string>());
        const double h_ours = core::hausdorff(input, ours).symmetric.max;
        const double h_vtk = vtk_out.triangles.empty() ? NAN : core::hausdorff(input, vtk_out).symmetric.max;
        std::printf("| %s (%zu triangles) | %.2f | %s | %.4f | %.4f | %.4f | %.4f |\n", name.c_str(),
                    input.n_triangles(), reduction, core::to_string(method).c_str(), theirs[0].get<double>(), h_vtk,
                    result.reduction_achieved, h_ours);
        EXPECT_TRUE(result.is_topology_preserved());
        if (method == DecimateMethod::pro) {
          EXPECT_GE(result.reduction_achieved, theirs[0].get<double>() - 0.02) << key.str();
        } else {
          EXPECT_GE(result.reduction_achieved, reduction - 0.01) << key.str();
        }
      }
    }
  }
}

}  // namespace

// A junction curve: the box [-1, 1] x [-1, 1] x [0, 8] cut by the plane x = 0 into material 1
// (x < 0) and 2 (x > 0). The interface (2|1) meets the outside (1|0, 2|0) along a rectangle whose
// inner vertices lie on its straight sides. DecimatePro removes them along the curve (error 0) and
// keeps its four corners (two creases there), so the curve ends as 4 edges; every face keeps the
// region pair of where it lies, no vertex moves, the topology stays. Quadric collapse leaves the
// curve's vertices where they are.
TEST(Decimate, RemovesAJunctionCurveAlongItself) {
  constexpr int length = 8;
  SurfaceMesh box;
  std::map<std::tuple<double, double, double>, int> index;
  const auto point = [&](Vec3 p) {
    const auto [it, is_new] = index.try_emplace({p.x, p.y, p.z}, static_cast<int>(box.points.size()));
    if (is_new) box.points.push_back(p);
    return it->second;
  };
  // A plane grid from o along du (nu cells) and dv (nv cells), its faces towards `normal`.
  const auto grid = [&](Vec3 o, Vec3 du, int nu, Vec3 dv, int nv, Vec3 normal, int region, int region2) {
    const bool flip = dot(cross(du, dv), normal) < 0;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const int a = point(o + double(i) * du + double(j) * dv), b = point(o + double(i + 1) * du + double(j) * dv),
                  c = point(o + double(i + 1) * du + double(j + 1) * dv),
                  d = point(o + double(i) * du + double(j + 1) * dv);
        for (const std::array<int, 3>& t : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
          box.triangles.push_back(flip ? std::array<int, 3>{t[0], t[2], t[1]} : t);
          box.region.push_back(region);
          box.region2.push_back(region2);
        }
      }
  };
  const Vec3 x{1, 0, 0}, y{0, 0.5, 0}, z{0, 0, 1};
  grid({-1, -1, 0}, y, 4, z, length, {-1, 0, 0}, 1, 0);
  grid({1, -1, 0}, y, 4, z, length, {1, 0, 0}, 2, 0);
  grid({0, -1, 0}, y, 4, z, length, {-1, 0, 0}, 2, 1);  // the interface, from 2 towards 1
  for (int m = 1; m <= 2; ++m) {
    const Vec3 start = {m == 1 ? -1.0 : 0.0, -1, 0};
    grid(start, x, 1, z, length, {0, -1, 0}, m, 0);
    grid(start + Vec3{0, 2, 0}, x, 1, z, length, {0, 1, 0}, m, 0);
    grid(start, x, 1, y, 4, {0, 0, -1}, m, 0);
    grid(start + Vec3{0, 0, double(length)}, x, 1, y, 4, {0, 0, 1}, m, 0);
  }
  const auto expected_pair = [](const SurfaceMesh& mesh, std::size_t f) {
    Vec3 c;
    for (int v : mesh.triangles[f]) c = c + (1.0 / 3) * mesh.points[static_cast<std::size_t>(v)];
    return std::abs(c.x) < 1e-9 ? std::array<int, 2>{2, 1} : std::array<int, 2>{c.x < 0 ? 1 : 2, 0};
  };
  const auto junction_edges = [](const SurfaceMesh& mesh) {
    const core::SurfaceTopology topology(mesh);
    int n = 0;
    for (std::size_t e = 0; e < topology.n_edges(); ++e)
      n += topology.is_non_manifold_edge(static_cast<int>(e)) ? 1 : 0;
    return n;
  };
  const int edges_in = junction_edges(box);
  ASSERT_EQ(edges_in, 2 * length + 2 * 4);
  const auto before = positions(box);
  for (DecimateMethod method : {DecimateMethod::pro, DecimateMethod::quadric}) {
    SurfaceMesh mesh = box;
    DecimateParams p = params_for(method, 0.99);  // as far as it goes
    p.preserve_topology = true;
    const auto result = core::decimate(mesh, p);
    const std::string name = core::to_string(method);
    ASSERT_EQ(mesh.region.size(), mesh.n_triangles());
    for (std::size_t f = 0; f < mesh.n_triangles(); ++f) {
      const auto pair = expected_pair(mesh, f);
      EXPECT_EQ(mesh.region[f], pair[0]) << name << " face " << f;
      EXPECT_EQ(mesh.region2[f], pair[1]) << name << " face " << f;
    }
    for (const Vec3& q : mesh.points) EXPECT_EQ(before.count({q.x, q.y, q.z}), 1u) << name;
    EXPECT_TRUE(result.is_topology_preserved()) << name;
    EXPECT_TRUE(core::find_self_intersections(mesh).empty()) << name;
    if (method == DecimateMethod::pro) {
      EXPECT_EQ(junction_edges(mesh), 4);
      EXPECT_EQ(result.junction_removals, static_cast<std::size_t>(edges_in - 4));
      std::printf("pro on the cut box: %zu -> %zu triangles, junction edges %d -> 4\n", result.faces_in,
                  result.faces_out, edges_in);
    } else {
      EXPECT_EQ(junction_edges(mesh), edges_in);
    }
  }
}
