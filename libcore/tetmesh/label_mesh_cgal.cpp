// The one file that includes CGAL's Mesh_3: a labelled voxel block meshed by Delaunay refinement,
// then Lloyd smoothing, sliver perturbation and exudation (CGAL 5.5, sequential).

#include "libcore/tetmesh/label_mesh_cgal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/Dump_c3t3.h>
#include <CGAL/Mesh_3/Mesher_3.h>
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
#include <limits>
#include <map>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "libcore/errors.h"
#include "libcore/surface/closest_point.h"
#include "libcore/tetmesh/label_stages/block_index.h"
#include "libcore/tetmesh/label_stages/label_function.h"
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

// A size that is finer where the block marks thin parts, at the voxel nearest to the point.
struct SizeField {
  const LabelBlock* block;
  double coarse;
  double fine;                                         // around thin parts of thin labels (kFineThinLabel)
  double fine_part;                                    // around thin parts of other labels (kFineThinPart)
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
    const std::size_t at = label_stages::offset_of(block->size, ijk[0], ijk[1], ijk[2]);
    if (!block->is_fine.empty() && block->is_fine[at] != 0)
      return std::min(size, block->is_fine[at] == kFineThinLabel ? fine : fine_part);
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

// Whether a surface vertex of the complex lies closer than `spacing` to `point`. Points that close
// to one already inserted (rays of nearby seeds meeting the surface at nearly the same place, probe
// points beside each other) would make tiny edges that the radius-edge criterion then refines
// around, multiplying the tets.
bool has_surface_vertex_within(const C3t3& c3t3, const Point& point, double spacing) {
  const Triangulation& tr = c3t3.triangulation();
  if (!(spacing > 0) || tr.dimension() != 3) return false;
  const Triangulation::Vertex_handle near = tr.nearest_power_vertex(point);
  return near != Triangulation::Vertex_handle() && !tr.is_infinite(near) && c3t3.in_dimension(near) < 3 &&
         CGAL::squared_distance(tr.geom_traits().construct_point_3_object()(tr.point(near)), point) < spacing * spacing;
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
  if (has_surface_vertex_within(c3t3, point, min_spacing)) return false;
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
// where the segment between the centres crosses the domain's boundary, unless the surface mesh
// passes within `tolerance` of that point. Voxel centres are located in block order, each from the
// cell of the one before, so the walks are short. A round after the first tests only the voxels in
// cells made since the one before: the refinement only inserts points, so every other cell, and
// the subdomain it gives its voxel centres, is as it was.
class VoxelCheck {
 public:
  VoxelCheck(C3t3& c3t3, const Domain& domain, const LabelBlock& block, double tolerance)
      : c3t3_(c3t3),
        domain_(domain),
        block_(block),
        tolerance_(tolerance),
        meshed_(block.subdomain.size(), -1),
        is_changed_(block.subdomain.size(), 1) {}

  // One round: insert(point, index) for each point found; returns how many it accepted.
  template <typename Insert>
  std::size_t round(Insert insert) {
    Triangulation& tr = c3t3_.triangulation();
    if (tr.dimension() != 3) return 0;
    if (has_run_) forget_changed_cells();
    has_run_ = true;
    stamp_ = newest_cell_stamp();
    const std::vector<std::pair<std::size_t, std::size_t>> lost = lost_pairs();
    std::fill(is_changed_.begin(), is_changed_.end(), 0);
    const auto intersection = domain_.construct_intersection_object();
    std::unordered_set<std::size_t> is_open;  // voxels with a crossing far from the surface
    const auto is_still_open = [this](std::size_t n) {
      return meshed_[n] != block_.subdomain[n] && was_open_.count(n) != 0;
    };
    std::size_t inserted = 0;
    Triangulation::Cell_handle hint;
    for (const auto& [n, m] : lost) {
      const auto hit = intersection(Kernel::Segment_3(centre(n), centre(m)));
      if (std::get<2>(hit) == 0) continue;
      const Point& p = std::get<0>(hit);
      // A centre on the wrong side of a surface that passes close by is the staircase of the
      // voxels, which the facet distance criterion already bounds; a point there would only refine.
      // But a voxel the surface still passes over after the last round gave it its far crossing (a
      // pit or a crevice one voxel wide, the far crossing at its bottom) gets every crossing with
      // its neighbours, the near ones on its walls too: a point at the bottom alone can stay a
      // vertex that no surface facet reaches (its Voronoi cell meets the pit's surface within one
      // of its faces), the pit still bridged.
      if (is_near_surface(p, hint)) {
        if (!is_still_open(n) && !is_still_open(m)) continue;
      } else {
        if (meshed_[n] != block_.subdomain[n]) is_open.insert(n);
        if (meshed_[m] != block_.subdomain[m]) is_open.insert(m);
      }
      if (!insert(p, std::get<1>(hit))) continue;
      ++inserted;
      hint = Triangulation::Cell_handle();  // the insertion may have removed it
    }
    was_open_ = std::move(is_open);
    return inserted;
  }

 private:
  Point centre(std::size_t n) const {
    const Vec3 c = label_stages::local_of(block_, n);
    return Point(c.x, c.y, c.z);
  }

  // The pairs of neighbours of different subdomains, one of them changed, whose centres are not
  // both in cells of their own subdomains.
  std::vector<std::pair<std::size_t, std::size_t>> lost_pairs() {
    Triangulation& tr = c3t3_.triangulation();
    const auto cwp = tr.geom_traits().construct_weighted_point_3_object();
    const std::size_t nx = static_cast<std::size_t>(block_.size[0]), ny = static_cast<std::size_t>(block_.size[1]),
                      nz = static_cast<std::size_t>(block_.size[2]);
    const std::size_t sy = nx, sz = nx * ny;
    Triangulation::Cell_handle hint;
    auto meshed_at = [&](std::size_t n) {
      if (meshed_[n] < 0) {
        hint = tr.locate(cwp(centre(n)), hint);
        meshed_[n] = static_cast<std::int16_t>(c3t3_.is_in_complex(hint) ? c3t3_.subdomain_index(hint) : 0);
      }
      return meshed_[n];
    };
    std::vector<std::pair<std::size_t, std::size_t>> lost;
    for (std::size_t n = 0; n < block_.subdomain.size(); ++n) {
      const std::size_t i = n % sy, j = (n / sy) % ny, k = n / sz;
      const std::uint8_t v = block_.subdomain[n];
      for (int axis = 0; axis < 3; ++axis) {
        const bool is_inside = axis == 0 ? i + 1 < nx : axis == 1 ? j + 1 < ny : k + 1 < nz;
        const std::size_t m = n + (axis == 0 ? 1 : axis == 1 ? sy : sz);
        if (!is_inside || block_.subdomain[m] == v || !(is_changed_[n] || is_changed_[m])) continue;
        // Both located: round() asks which of the two is on the wrong side.
        const bool is_n_lost = meshed_at(n) != v, is_m_lost = meshed_at(m) != block_.subdomain[m];
        if (is_n_lost || is_m_lost) lost.emplace_back(n, m);
      }
    }
    return lost;
  }

  std::size_t newest_cell_stamp() const {
    std::size_t newest = 0;
    for (auto c = c3t3_.triangulation().all_cells_begin(); c != c3t3_.triangulation().all_cells_end(); ++c)
      newest = std::max(newest, c->time_stamp());
    return newest;
  }

  // The voxels in the bounding boxes of the cells made since the last round are located again.
  void forget_changed_cells() {
    const Triangulation& tr = c3t3_.triangulation();
    const auto cp = tr.geom_traits().construct_point_3_object();
    for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
      if (c->time_stamp() <= stamp_) continue;
      std::array<int, 3> lo, hi;
      for (std::size_t a = 0; a < 3; ++a) {
        double low = std::numeric_limits<double>::infinity(), high = -low;
        for (int corner = 0; corner < 4; ++corner) {
          const double x = CGAL::to_double(cp(tr.point(c, corner))[static_cast<int>(a)]);
          low = std::min(low, x), high = std::max(high, x);
        }
        lo[a] = std::max(0, static_cast<int>(std::ceil(low / block_.spacing[a])));
        hi[a] = std::min(block_.size[a] - 1, static_cast<int>(std::floor(high / block_.spacing[a])));
      }
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const std::size_t n = label_stages::offset_of(block_.size, i, j, k);
            is_changed_[n] = 1;
            meshed_[n] = -1;
          }
    }
  }

  // Whether a facet of the complex lies within the tolerance of p: a walk from the cell holding p
  // through the facets that are that close (the ball around p meets no other cell).
  bool is_near_surface(const Point& p, Triangulation::Cell_handle& hint) const {
    const Triangulation& tr = c3t3_.triangulation();
    const auto cp = tr.geom_traits().construct_point_3_object();
    hint = tr.locate(tr.geom_traits().construct_weighted_point_3_object()(p), hint);
    const Vec3 q{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    const double reach = tolerance_ * tolerance_;
    std::vector<Triangulation::Cell_handle> todo{hint};
    std::unordered_set<const void*> seen{&*hint};
    while (!todo.empty()) {
      const Triangulation::Cell_handle c = todo.back();
      todo.pop_back();
      for (int f = 0; f < 4; ++f) {
        Vec3 corner[3];
        bool is_finite = true;
        for (int k = 0; k < 3; ++k) {
          const Triangulation::Vertex_handle v = c->vertex((f + 1 + k) & 3);
          if (tr.is_infinite(v)) is_finite = false;
          if (!is_finite) break;
          const Point x = cp(tr.point(v));
          corner[k] = {CGAL::to_double(x.x()), CGAL::to_double(x.y()), CGAL::to_double(x.z())};
        }
        if (!is_finite || squared_norm(closest_point_on_triangle(q, corner[0], corner[1], corner[2]) - q) > reach)
          continue;
        if (c3t3_.is_in_complex(c, f)) return true;
        const Triangulation::Cell_handle next = c->neighbor(f);
        if (seen.insert(&*next).second) todo.push_back(next);
      }
    }
    return false;
  }

  C3t3& c3t3_;
  const Domain& domain_;
  const LabelBlock& block_;
  double tolerance_;
  std::vector<std::int16_t> meshed_;      // subdomain of the cell at each centre, -1 = not located
  std::vector<std::uint8_t> is_changed_;  // voxels whose pairs are tested in the next round
  std::size_t stamp_ = 0;                 // newest cell when the last round began
  bool has_run_ = false;
  std::unordered_set<std::size_t> was_open_;  // voxels with a far crossing in the last round
};

// Surface points added to a refined complex, refined around them only. CGAL's facet and cell
// refinement levels, built as Mesher_3 builds them, with empty queues and the facets' visitor
// active from the start (Mesher_3 turns it on after the surface stage): the complex is complete,
// so only the elements that the new points change enter the queues. refine_mesh_3 would clear the
// complex and test every facet and cell of the triangulation again: on the whole frog, two such
// rescans for 3,000 points took most of the voxel check's 76 s.
class LocalRefiner {
  using Mesher = CGAL::Mesh_3::Mesher_3<C3t3, Criteria, Domain>;

 public:
  LocalRefiner(C3t3& c3t3, const Domain& domain, const Criteria& criteria)
      : c3t3_(c3t3),
        facets_(c3t3.triangulation(), criteria.facet_criteria_object(), domain, null_level_, c3t3, 0, 0, nullptr),
        cells_(c3t3.triangulation(), criteria.cell_criteria_object(), domain, facets_, c3t3, 0, nullptr),
        facets_visitor_(&cells_, &null_visitor_),
        cells_visitor_(facets_visitor_) {
    facets_visitor_.activate();
  }

  // Inserts `point` on surface patch `index` as Refine_facets_3 inserts its refinement points (the
  // facets and cells of its conflict zone leave the complex, the new ones are tested and queued),
  // unless a surface vertex lies closer than `min_spacing` or the point is a vertex already.
  bool insert(const Point& point, const Domain::Index& index, double min_spacing) {
    Triangulation& tr = c3t3_.triangulation();
    if (has_surface_vertex_within(c3t3_, point, min_spacing)) return false;
    const Triangulation::Weighted_point wp = tr.geom_traits().construct_weighted_point_3_object()(point);
    bool is_in_zone = false;
    auto zone = facets_.conflicts_zone(wp, Triangulation::Facet(), is_in_zone);
    if (zone.locate_type == Triangulation::VERTEX || zone.cells.empty()) return false;
    Triangulation::Facet none;
    facets_.before_insertion(none, wp, zone, facets_visitor_);
    const Triangulation::Vertex_handle v = facets_.insert(wp, zone);
    c3t3_.set_dimension(v, 2);
    c3t3_.set_index(v, index);
    facets_.after_insertion(v, facets_visitor_);
    return true;
  }

  // Refines the queued facets, then cells, as Mesher_3 does, until every criterion holds again.
  void refine() { cells_.refine(cells_visitor_); }

 private:
  C3t3& c3t3_;
  CGAL::Mesh_3::Null_mesher_level null_level_;
  CGAL::Null_mesh_visitor null_visitor_;
  typename Mesher::Facets_level facets_;
  typename Mesher::Cells_level cells_;
  typename Mesher::Facets_visitor facets_visitor_;
  typename Mesher::Cells_visitor cells_visitor_;
};

// The complex as plain arrays, each sized exactly before it is filled: on the whole frog the
// triangulation holds 1.26 GB when this runs, and vectors grown by doubling (up to twice what they
// hold) and a rehashed vertex map came on top of it.
CgalMesh extract(const C3t3& c3t3) {
  CgalMesh out;
  out.tets.reserve(c3t3.number_of_cells_in_complex());
  out.tet_subdomain.reserve(c3t3.number_of_cells_in_complex());
  out.points.reserve(c3t3.triangulation().number_of_vertices());
  out.facets.reserve(c3t3.number_of_facets_in_complex());
  out.facet_inner.reserve(c3t3.number_of_facets_in_complex());
  out.facet_outer.reserve(c3t3.number_of_facets_in_complex());
  std::unordered_map<const void*, int> index;
  index.reserve(c3t3.triangulation().number_of_vertices());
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
    const SizeField facet_size{&block, criteria.facet_size, criteria.fine_facet_size, criteria.thin_part_facet_size};
    // Thin parts of thicker labels differ only in their facet size.
    const SizeField facet_distance{&block, criteria.facet_distance, criteria.fine_facet_distance,
                                   criteria.fine_facet_distance};
    const SizeField cell_size{&block,
                              criteria.cell_size.empty() ? 0.0 : criteria.cell_size[0],
                              criteria.fine_cell_size,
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
      LocalRefiner refiner(c3t3, domain, mesh_criteria);
      VoxelCheck check(c3t3, domain, block, tolerance);
      for (int round = 0; round < criteria.probe_rounds; ++round) {
        const std::size_t added =
            check.round([&](const Point& p, const Domain::Index& index) { return refiner.insert(p, index, spacing); });
        out.probe_points.push_back(added);
        if (added == 0) break;
        refiner.refine();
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
