// The one file that includes CGAL's Mesh_3: a labelled voxel block meshed by Delaunay refinement,
// then Lloyd smoothing, sliver perturbation and exudation (CGAL 5.5, sequential).

#include "libcore/tetmesh/label_mesh_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/Dump_c3t3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/lloyd_optimize_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <random>
#include <unordered_map>

#include "libcore/errors.h"
#include "libcore/surface/closest_point.h"
#include "libcore/util/seconds_since.h"

// The Mesh_3 types, in a namespace of their own so that the specialisation below can name them.
namespace core::detail::mesh3 {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<Kernel>;
using Triangulation = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation>;
using Point = Kernel::Point_3;
using FT = Kernel::FT;
}  // namespace core::detail::mesh3

// CGAL 5.5 writes the whole complex to dump-bug.mesh and dump-bug.binary.cgal in the working folder
// (375 MB on the whole frog) before it throws "already inserted on surface" from the facet
// refinement. A tool must not leave such files: the dump does nothing here, the error still comes.
namespace CGAL {
template <>
struct Dump_c3t3<core::detail::mesh3::C3t3, true> {
  void dump_c3t3(const core::detail::mesh3::C3t3&, const std::string&) const {}
};
template <>
struct Dump_c3t3<core::detail::mesh3::C3t3, false> {
  void dump_c3t3(const core::detail::mesh3::C3t3&, const std::string&) const {}
};
}  // namespace CGAL

namespace core::detail {

using namespace mesh3;

namespace {

std::size_t voxel_offset(const LabelBlock& block, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(block.size[0]) *
             (static_cast<std::size_t>(j) + static_cast<std::size_t>(block.size[1]) * static_cast<std::size_t>(k));
}

// A size that is finer where the block marks thin parts, at the voxel nearest to the point.
struct SizeField {
  const LabelBlock* block;
  double coarse;
  double fine;
  const std::vector<double>* per_subdomain = nullptr;  // cells: coarse size by subdomain
  double grading = 0;                                  // cells: mm of size per voxel of depth
  double max_factor = 1;                               // cells: graded sizes stop at this multiple

  FT operator()(const Point& p, const int dimension, const Domain::Index& index) const {
    double size = coarse;
    if (per_subdomain != nullptr && dimension == 3) {
      if (const int* subdomain = boost::get<int>(&index))
        if (*subdomain > 0 && static_cast<std::size_t>(*subdomain) < per_subdomain->size())
          size = (*per_subdomain)[static_cast<std::size_t>(*subdomain)];
    }
    const bool is_graded = grading > 0 && dimension == 3 && !block->depth.empty();
    if (block->is_fine.empty() && !is_graded) return size;
    int ijk[3];
    for (int a = 0; a < 3; ++a) {
      const double u = std::round(CGAL::to_double(p[a]) / block->spacing[static_cast<std::size_t>(a)]);
      ijk[a] = static_cast<int>(std::min(std::max(u, 0.0), double(block->size[static_cast<std::size_t>(a)] - 1)));
    }
    const std::size_t at = voxel_offset(*block, ijk[0], ijk[1], ijk[2]);
    if (!block->is_fine.empty() && block->is_fine[at] != 0) return std::min(size, fine);
    if (is_graded) size = std::min(max_factor * size, size + grading * block->depth[at]);
    return size;
  }
};

// Ray directions: the 6 axes and the 8 diagonals, turned by a rotation drawn from `seed` (seed 0
// keeps them as they are), so another seed starts from other surface points.
std::vector<Kernel::Vector_3> ray_directions(unsigned seed) {
  std::vector<std::array<double, 3>> d = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const double s = 1 / std::sqrt(3.0);
  for (int m = 0; m < 8; ++m) d.push_back({(m & 1) ? s : -s, (m & 2) ? s : -s, (m & 4) ? s : -s});
  double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (seed != 0) {
    // A uniform random rotation from a unit quaternion (Shoemake), from a fixed-algorithm generator.
    std::mt19937 generator(seed);
    auto uniform = [&generator] { return static_cast<double>(generator()) / 4294967296.0; };
    const double u1 = uniform(), u2 = uniform() * 2 * M_PI, u3 = uniform() * 2 * M_PI;
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const double w = a * std::sin(u2), x = a * std::cos(u2), y = b * std::sin(u3), z = b * std::cos(u3);
    const double q[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                         2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                         2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
    std::copy(q, q + 9, r);
  }
  std::vector<Kernel::Vector_3> out;
  for (const auto& v : d)
    out.emplace_back(r[0] * v[0] + r[1] * v[1] + r[2] * v[2], r[3] * v[0] + r[4] * v[1] + r[5] * v[2],
                     r[6] * v[0] + r[7] * v[1] + r[8] * v[2]);
  return out;
}

// Inserts `point` (on the surface patch `index`) as a surface vertex, unless a vertex lies closer
// than `min_spacing` or the point would be hidden. CGAL's own insertion of initial points, as in
// initialize_triangulation_from_labeled_image (Mesh_3 5.5).
bool insert_surface_point(C3t3& c3t3, const Point& point, const Domain::Index& index, double min_spacing) {
  Triangulation& tr = c3t3.triangulation();
  const auto cwsr = tr.geom_traits().compare_weighted_squared_radius_3_object();
  const auto cp = tr.geom_traits().construct_point_3_object();
  const auto cwp = tr.geom_traits().construct_weighted_point_3_object();
  const Triangulation::Weighted_point wp = cwp(point);
  // Points closer than the spacing to one already inserted (rays of nearby seeds meeting the
  // surface at nearly the same place) would make tiny edges that the radius-edge criterion
  // then refines around, multiplying the tets.
  if (min_spacing > 0 && tr.dimension() == 3) {
    const Triangulation::Vertex_handle near = tr.nearest_power_vertex(point);
    if (near != Triangulation::Vertex_handle() && !tr.is_infinite(near) && c3t3.in_dimension(near) < 3 &&
        CGAL::squared_distance(cp(tr.point(near)), point) < min_spacing * min_spacing)
      return false;
  }
  Triangulation::Locate_type lt;
  int li = 0, lj = 0;
  const Triangulation::Cell_handle cell = tr.locate(wp, lt, li, lj);
  if (lt != Triangulation::OUTSIDE_AFFINE_HULL) {  // would the point be hidden?
    if (tr.dimension() == 1 && tr.side_of_power_segment(cell, wp, true) != CGAL::ON_BOUNDED_SIDE) return false;
    if (tr.dimension() == 2 && tr.side_of_power_circle(cell, 3, wp, true) != CGAL::ON_BOUNDED_SIDE) return false;
    if (tr.dimension() == 3 && tr.side_of_power_sphere(cell, wp, true) != CGAL::ON_BOUNDED_SIDE) return false;
  }
  std::vector<Triangulation::Vertex_handle> conflicts;
  if (tr.dimension() == 3) {
    tr.vertices_on_conflict_zone_boundary(wp, cell, std::back_inserter(conflicts));
  } else {
    for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
      if (cwsr(tr.point(v), FT(0)) == CGAL::SMALLER) conflicts.push_back(v);
  }
  for (const auto& v : conflicts) {  // inside a weighted (protecting) ball: there are none here, kept as CGAL's
    if (tr.is_infinite(v) || cwsr(tr.point(v), FT(0)) == CGAL::EQUAL) continue;
    if (cwsr(tr.point(v), -tr.min_squared_distance(point, cp(tr.point(v)))) != CGAL::LARGER) return false;
  }
  const Triangulation::Vertex_handle v = tr.insert(wp);
  if (v == Triangulation::Vertex_handle()) return false;
  c3t3.set_dimension(v, 2);
  c3t3.set_index(v, index);
  return true;
}

// The first surface points: from each seed, rays to where the label changes, inserted as surface
// vertices. This is CGAL's initialize_triangulation_from_labeled_image (Mesh_3 5.5) with our seeds
// (one per connected component, plus the thin parts) and without its printing to std::cout.
void insert_initial_points(C3t3& c3t3, const Domain& domain, const std::vector<CgalSeed>& seeds, unsigned seed) {
  const auto intersection = domain.construct_intersection_object();
  const std::vector<Kernel::Vector_3> directions = ray_directions(seed);
  for (const CgalSeed& s : seeds) {
    const Point start(s.point.x, s.point.y, s.point.z);
    for (const auto& direction : directions) {
      const auto hit = intersection(Kernel::Segment_3(start, start + s.reach * direction));
      if (std::get<2>(hit) == 0) continue;
      insert_surface_point(c3t3, std::get<0>(hit), std::get<1>(hit), s.min_spacing);
    }
  }
}

// The voxel check (CgalCriteria::probe_rounds): every pair of 6-neighbour voxels of different
// subdomains whose centres do not both lie in cells of their own subdomains gets a surface point
// where the segment between the centres crosses the domain's boundary. Returns how many were
// inserted. Voxel centres are located in block order, each from the cell of the one before, so
// the walks are short; each centre is located once.
std::size_t insert_probe_points(C3t3& c3t3, const Domain& domain, const LabelBlock& block, double min_spacing,
                                double tolerance) {
  Triangulation& tr = c3t3.triangulation();
  if (tr.dimension() != 3) return 0;
  const auto cwp = tr.geom_traits().construct_weighted_point_3_object();
  const auto intersection = domain.construct_intersection_object();
  const std::size_t nx = static_cast<std::size_t>(block.size[0]), ny = static_cast<std::size_t>(block.size[1]),
                    nz = static_cast<std::size_t>(block.size[2]);
  const std::size_t sy = nx, sz = nx * ny;
  auto centre = [&](std::size_t n) {
    return Point(static_cast<double>(n % sy) * block.spacing[0], static_cast<double>((n / sy) % ny) * block.spacing[1],
                 static_cast<double>(n / sz) * block.spacing[2]);
  };
  std::vector<std::int16_t> meshed(block.subdomain.size(), -1);  // subdomain of the cell at the centre
  Triangulation::Cell_handle hint;
  auto meshed_at = [&](std::size_t n) {
    if (meshed[n] < 0) {
      hint = tr.locate(cwp(centre(n)), hint);
      meshed[n] = static_cast<std::int16_t>(c3t3.is_in_complex(hint) ? c3t3.subdomain_index(hint) : 0);
    }
    return meshed[n];
  };
  std::vector<std::pair<std::size_t, std::size_t>> lost;
  for (std::size_t n = 0; n < block.subdomain.size(); ++n) {
    const std::size_t i = n % sy, j = (n / sy) % ny, k = n / sz;
    const std::uint8_t v = block.subdomain[n];
    for (int axis = 0; axis < 3; ++axis) {
      const bool is_inside = axis == 0 ? i + 1 < nx : axis == 1 ? j + 1 < ny : k + 1 < nz;
      const std::size_t m = n + (axis == 0 ? 1 : axis == 1 ? sy : sz);
      if (!is_inside || block.subdomain[m] == v) continue;
      if (meshed_at(n) != v || meshed_at(m) != block.subdomain[m]) lost.emplace_back(n, m);
    }
  }
  if (lost.empty()) return 0;
  // Of those, the ones whose crossing point is farther than `tolerance` from the surface mesh: a
  // centre on the wrong side of a surface that passes close by is the staircase of the voxels,
  // which the facet distance criterion already bounds; a point there would only refine.
  SurfaceMesh surface;
  const auto cp = tr.geom_traits().construct_point_3_object();
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    const int first = static_cast<int>(surface.points.size());
    for (int corner = 1; corner <= 3; ++corner) {
      const Point p = cp(tr.point(f->first->vertex((f->second + corner) & 3)));
      surface.points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    surface.triangles.push_back({first, first + 1, first + 2});
  }
  if (surface.triangles.empty()) return 0;
  const ClosestPointTree tree(surface);
  std::size_t inserted = 0;
  for (const auto& [n, m] : lost) {
    const auto hit = intersection(Kernel::Segment_3(centre(n), centre(m)));
    if (std::get<2>(hit) == 0) continue;
    const Point& p = std::get<0>(hit);
    std::optional<Vec3> near;
    if (tree.squared_distance({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}, near) <=
        tolerance * tolerance)
      continue;
    if (insert_surface_point(c3t3, p, std::get<1>(hit), min_spacing)) ++inserted;
  }
  return inserted;
}

CgalMesh extract(const C3t3& c3t3) {
  CgalMesh out;
  std::unordered_map<const void*, int> index;
  auto id = [&](Triangulation::Vertex_handle v) {
    auto [it, is_new] = index.emplace(&*v, static_cast<int>(out.points.size()));
    if (is_new) {
      const Point p = c3t3.triangulation().geom_traits().construct_point_3_object()(c3t3.triangulation().point(v));
      out.points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    return it->second;
  };
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    out.tets.push_back({id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)), id(c->vertex(3))});
    out.tet_subdomain.push_back(static_cast<int>(c3t3.subdomain_index(c)));
  }
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    const Triangulation::Cell_handle c = f->first;
    const int i = f->second;
    const Triangulation::Cell_handle mirror = c->neighbor(i);
    const int inner = c3t3.is_in_complex(c) ? static_cast<int>(c3t3.subdomain_index(c)) : 0;
    const int outer = c3t3.is_in_complex(mirror) ? static_cast<int>(c3t3.subdomain_index(mirror)) : 0;
    std::array<int, 3> t = {id(c->vertex((i + 1) & 3)), id(c->vertex((i + 2) & 3)), id(c->vertex((i + 3) & 3))};
    // Oriented by geometry rather than by index convention: the normal leaves the inner cell, i.e.
    // points away from c's opposite vertex (or towards the mirror's when c's is the infinite vertex).
    const bool c_finite = !c3t3.triangulation().is_infinite(c->vertex(i));
    const Triangulation::Vertex_handle apex = c_finite ? c->vertex(i) : mirror->vertex(mirror->index(c));
    const Point apex_point =
        c3t3.triangulation().geom_traits().construct_point_3_object()(c3t3.triangulation().point(apex));
    const Vec3 a = out.points[static_cast<std::size_t>(t[0])], b = out.points[static_cast<std::size_t>(t[1])],
               d = out.points[static_cast<std::size_t>(t[2])];
    const Vec3 q{CGAL::to_double(apex_point.x()), CGAL::to_double(apex_point.y()), CGAL::to_double(apex_point.z())};
    const bool normal_towards_apex = dot(cross(b - a, d - a), q - a) > 0;
    // Wanted: the normal leaves the inner subdomain. Inner is c's side unless c is outside.
    const bool inner_is_c = inner != 0;
    const bool apex_on_inner_side = c_finite == inner_is_c;
    if (normal_towards_apex == apex_on_inner_side) std::swap(t[1], t[2]);
    if (inner == 0) {
      out.facet_inner.push_back(outer);
      out.facet_outer.push_back(0);
    } else {
      out.facet_inner.push_back(inner);
      out.facet_outer.push_back(outer);
    }
    out.facets.push_back(t);
  }
  return out;
}

}  // namespace

int subdomain_at(const LabelBlock& block, const Vec3& local) {
  const double u[3] = {local.x / block.spacing[0], local.y / block.spacing[1], local.z / block.spacing[2]};
  int base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(u[a]);
    if (!(f >= 0) || f + 1 > block.size[static_cast<std::size_t>(a)] - 1) return 0;  // the margin is background
    base[a] = static_cast<int>(f);
    frac[a] = u[a] - f;
  }
  int labels[8];
  double weights[8];
  int n = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const int label = block.subdomain[voxel_offset(block, base[0] + di, base[1] + dj, base[2] + dk)];
    const double w = (di ? frac[0] : 1 - frac[0]) * (dj ? frac[1] : 1 - frac[1]) * (dk ? frac[2] : 1 - frac[2]);
    int m = 0;
    while (m < n && labels[m] != label) ++m;
    if (m == n) {
      labels[n] = label;
      weights[n++] = 0;
    }
    weights[m] += w;
  }
  int best = 0;
  for (int m = 1; m < n; ++m)
    if (weights[m] > weights[best]) best = m;
  return labels[best];
}

CgalMesh cgal_mesh_labels(const LabelBlock& block, const CgalCriteria& criteria, const std::vector<CgalSeed>& seeds,
                          const CgalQualityPlan& plan, unsigned seed) {
  namespace params = CGAL::parameters;
  using clock = std::chrono::steady_clock;
  try {
    const CGAL::Bbox_3 bbox(0, 0, 0, (block.size[0] - 1) * block.spacing[0], (block.size[1] - 1) * block.spacing[1],
                            (block.size[2] - 1) * block.spacing[2]);
    CGAL::Random random(seed);
    const LabelBlock* image = &block;
    Domain domain(
        params::function =
            [image](const Point& p) {
              return subdomain_at(*image, {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
            },
        params::bounding_object = bbox, params::relative_error_bound = criteria.relative_error_bound,
        params::p_rng = &random);
    const SizeField facet_size{&block, criteria.facet_size, criteria.fine_facet_size};
    const SizeField facet_distance{&block, criteria.facet_distance, criteria.fine_facet_distance};
    const SizeField cell_size{&block,
                              criteria.cell_size.empty() ? 0.0 : criteria.cell_size[0],
                              criteria.fine_cell_size,
                              &criteria.cell_size,
                              criteria.grading,
                              criteria.max_cell_factor};
    const Criteria mesh_criteria(params::facet_angle = criteria.facet_angle, params::facet_size = facet_size,
                                 params::facet_distance = facet_distance,
                                 params::cell_radius_edge_ratio = criteria.cell_radius_edge,
                                 params::cell_size = cell_size);

    CgalMesh out;
    C3t3 c3t3;
    auto start = clock::now();
    insert_initial_points(c3t3, domain, seeds, seed);
    if (c3t3.triangulation().dimension() != 3)  // too few points: CGAL's own fallback
      CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, mesh_criteria, 20);
    const std::size_t initial = c3t3.triangulation().number_of_vertices();
    out.phases.push_back({"initial_points", seconds_since(start)});

    start = clock::now();
    CGAL::refine_mesh_3(c3t3, domain, mesh_criteria, params::no_perturb(), params::no_exude(), params::no_lloyd(),
                        params::no_odt());
    out.phases.push_back({"refine", seconds_since(start)});
    if (criteria.probe_rounds > 0) {
      start = clock::now();
      // Both follow the sizes: a coarser mesh asked for is not refined back to the voxels.
      const double spacing = criteria.probe_spacing > 0 ? criteria.probe_spacing : 0.35 * criteria.facet_size;
      const double tolerance = criteria.probe_tolerance > 0 ? criteria.probe_tolerance : 1.5 * criteria.facet_distance;
      for (int round = 0; round < criteria.probe_rounds; ++round) {
        const std::size_t added = insert_probe_points(c3t3, domain, block, spacing, tolerance);
        out.probe_points.push_back(added);
        if (added == 0) break;
        CGAL::refine_mesh_3(c3t3, domain, mesh_criteria, params::no_perturb(), params::no_exude(), params::no_lloyd(),
                            params::no_odt());
      }
      out.phases.push_back({"probe", seconds_since(start)});
    }
    if (plan.lloyd_iterations > 0) {
      start = clock::now();
      CGAL::lloyd_optimize_mesh_3(c3t3, domain, params::time_limit = plan.phase_time_limit,
                                  params::max_iteration_number = plan.lloyd_iterations);
      out.phases.push_back({"lloyd", seconds_since(start)});
    }
    if (!plan.perturb_bounds.empty()) {
      start = clock::now();
      for (const double bound : plan.perturb_bounds)
        CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = plan.phase_time_limit, params::sliver_bound = bound);
      out.phases.push_back({"perturb", seconds_since(start)});
    }
    if (plan.exude_bound >= 0) {
      start = clock::now();
      CGAL::exude_mesh_3(c3t3, params::time_limit = plan.phase_time_limit, params::sliver_bound = plan.exude_bound);
      out.phases.push_back({"exude", seconds_since(start)});
    }
    std::vector<CgalPhase> phases = std::move(out.phases);
    std::vector<std::size_t> probe_points = std::move(out.probe_points);
    out = extract(c3t3);
    out.phases = std::move(phases);
    out.probe_points = std::move(probe_points);
    out.initial_points = initial;
    return out;
  } catch (const core::Error&) {
    throw;
  } catch (const std::exception& e) {
    // CGAL's messages span lines ("CGAL ERROR: assertion violation!\nFile: ...\nLine: ..."): one line.
    std::string what = e.what();
    while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
    for (char& ch : what)
      if (ch == '\n') ch = ' ';
    throw ProcessingError("CGAL Mesh_3 failed: " + what);
  }
}

}  // namespace core::detail
