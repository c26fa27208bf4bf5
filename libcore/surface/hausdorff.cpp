// Metro's distance with CGAL's AABB tree; CGAL stays in this file (hausdorff.h and the sampler are free of it).
#include "libcore/surface/hausdorff.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>
#include <boost/iterator/counting_iterator.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "libcore/errors.h"
#include "libcore/surface/surface_sampling.h"

namespace core {

namespace {

// Distances are constructions (projections), not predicates: plain doubles are what we want, and
// exact kernels would only be slower.
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;

Point to_point(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

// The closest point of segment ab to p.
Vec3 closest_on_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double ll = dot(ab, ab);
  if (!(ll > 0)) return a;
  const double t = std::clamp(dot(p - a, ab) / ll, 0.0, 1.0);
  return a + t * ab;
}

// The closest point of triangle abc to p, by the Voronoi regions of its vertices, edges and face
// (Ericson, Real-Time Collision Detection, 5.1.5). A triangle with collinear corners is the longest
// of its sides.
Vec3 closest_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  if (cross(ab, ac) == Vec3{0, 0, 0}) {
    const double l_ab = squared_norm(ab), l_bc = squared_norm(c - b), l_ca = squared_norm(ac);
    if (l_ab >= l_bc && l_ab >= l_ca) return closest_on_segment(p, a, b);
    return l_bc >= l_ca ? closest_on_segment(p, b, c) : closest_on_segment(p, c, a);
  }
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + (vb * denominator) * ab + (vc * denominator) * ac;
}

double squared_distance_to_box(const Vec3& p, const CGAL::Bbox_3& box) {
  const double dx = std::max(std::max(box.xmin() - p.x, p.x - box.xmax()), 0.0);
  const double dy = std::max(std::max(box.ymin() - p.y, p.y - box.ymax()), 0.0);
  const double dz = std::max(std::max(box.zmin() - p.z, p.z - box.zmax()), 0.0);
  return dx * dx + dy * dy + dz * dz;
}

// One triangle of a surface, as an AABB tree primitive. It keeps its own copy of the corners, so
// the tree needs nothing else while it is sorted and searched (and the primitives sit in tree order
// in memory, which keeps the searches cache-friendly).
class FacePrimitive {
 public:
  using Point = Kernel::Point_3;
  using Datum = Kernel::Triangle_3;
  using Datum_reference = const Kernel::Triangle_3&;
  using Id = std::size_t;  //!< the face index

  FacePrimitive(boost::counting_iterator<std::size_t> face, const SurfaceMesh* mesh) : id_(*face) {
    const auto& t = mesh->triangles[id_];
    triangle_ = {to_point(mesh->points[static_cast<std::size_t>(t[0])]),
                 to_point(mesh->points[static_cast<std::size_t>(t[1])]),
                 to_point(mesh->points[static_cast<std::size_t>(t[2])])};
  }
  Datum_reference datum() const { return triangle_; }
  Id id() const { return id_; }
  Point reference_point() const { return triangle_[0]; }

 private:
  Id id_;
  Triangle triangle_;
};

using Traits = CGAL::AABB_traits<Kernel, FacePrimitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Node = CGAL::AABB_node<Traits>;

// A closest-point search for CGAL's AABB_tree::traversal_with_priority: the nearer child box is
// visited first and boxes farther than the best distance so far are skipped. CGAL's own
// closest_point() visits children left to right, needs a KD-tree of the triangles for a starting
// point, and projects with Construct_projected_point_3, which is slower and mishandles collinear
// triangles (it picks their side by signed coordinate maxima, which can be a shorter side).
class ClosestPointSearch {
 public:
  using Priority = double;  // larger first: minus the squared distance to the box

  //! \param start a point of the surface near the query, or none (then the first leaf reached sets the bound)
  ClosestPointSearch(const Vec3& query, const std::optional<Vec3>& start) : query_(query) {
    if (start) {
      closest_ = *start;
      best_ = squared_norm(*start - query);
    }
  }

  bool go_further() const { return true; }
  void intersection(const Point&, const FacePrimitive& primitive) {
    const Triangle& t = primitive.datum();
    const Vec3 candidate = closest_on_triangle(query_, to_vec(t[0]), to_vec(t[1]), to_vec(t[2]));
    const double d2 = squared_norm(candidate - query_);
    if (d2 < best_) {
      best_ = d2;
      closest_ = candidate;
    }
  }
  bool do_intersect(const Point&, const Node& node) const {
    return squared_distance_to_box(query_, node.bbox()) < best_;
  }
  std::pair<bool, Priority> do_intersect_with_priority(const Point&, const Node& node) const {
    const double d2 = squared_distance_to_box(query_, node.bbox());
    return {d2 < best_, -d2};
  }

  const Vec3& closest() const { return closest_; }
  double squared_distance() const { return best_; }

 private:
  Vec3 query_, closest_;
  double best_ = std::numeric_limits<double>::infinity();
};

// The exact distance to the triangles of one surface.
class SurfaceDistance {
 public:
  //! \pre the mesh passed SurfaceSampler's checks (indices in range, finite coordinates)
  explicit SurfaceDistance(const SurfaceMesh& mesh)
      : tree_(boost::counting_iterator<std::size_t>(0), boost::counting_iterator<std::size_t>(mesh.triangles.size()),
              &mesh) {
    tree_.do_not_accelerate_distance_queries();  // the searches need no KD-tree (see ClosestPointSearch)
    tree_.build();                               // now, once: the lazy build on a first query is not for threads
  }

  // Squared distance from `p` to the surface. `hint`, when set, is a point of the surface near p
  // (the previous answer: samples come in spatially coherent runs) and bounds the search from the
  // start; it becomes the closest point found.
  double squared_distance(const Vec3& p, std::optional<Vec3>& hint) const {
    ClosestPointSearch search(p, hint);
    tree_.traversal_with_priority(to_point(p), search);
    hint = search.closest();
    return search.squared_distance();
  }

 private:
  Tree tree_;
};

// Runs the jobs on up to `threads` threads. An exception from a job is rethrown after all have
// finished, the one of the lowest-numbered job if several fail, so errors do not depend on timing.
void run_jobs(const std::vector<std::function<void()>>& jobs, int threads) {
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      try {
        jobs[i]();
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t n_threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), jobs.size());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n_threads; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
}

// Sums of one chunk of samples; merged in chunk order so that the result is independent of threads.
struct Sums {
  double max = 0, vertex_max = 0;
  double weight = 0, weighted = 0, weighted_squares = 0;

  void merge(const Sums& other) {
    max = std::max(max, other.max);
    vertex_max = std::max(vertex_max, other.vertex_max);
    weight += other.weight;
    weighted += other.weighted;
    weighted_squares += other.weighted_squares;
  }
};

// One direction: the samples of `from` and the distance to the other surface.
struct Direction {
  const SurfaceMesh& from;
  const SurfaceSampler& sampler;
  const SurfaceDistance& to;
  std::vector<double>* per_vertex;  // when not null, each vertex's distance
  std::vector<Sums> chunks;

  DistanceStats stats() const {
    const Sums total = sum();
    return {total.max, total.weighted / total.weight, std::sqrt(total.weighted_squares / total.weight)};
  }
  Sums sum() const {
    Sums total;
    for (const Sums& sums : chunks) total.merge(sums);
    return total;
  }
};

// Bounding box corners of the vertices the triangles use.
void extend_box(const SurfaceMesh& mesh, Vec3& low, Vec3& high) {
  for (const auto& t : mesh.triangles)
    for (int v : t) {
      const Vec3& p = mesh.points[static_cast<std::size_t>(v)];
      low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
      high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
    }
}

}  // namespace

HausdorffResult hausdorff(const SurfaceMesh& a, const SurfaceMesh& b, const HausdorffOptions& options,
                          Progress progress) {
  const int threads = std::max(1, options.threads);
  // The samplers check both surfaces (triangles, indices, finite coordinates, area) before any tree
  // is built on them.
  SamplingOptions sampling;
  sampling.samples = options.samples;
  sampling.seed = options.seed;
  std::optional<SurfaceSampler> sampler_a, sampler_b;
  auto plan = [&](std::optional<SurfaceSampler>& sampler, const SurfaceMesh& mesh, const std::string& name) {
    try {
      sampler.emplace(mesh, sampling);
    } catch (const InputError& error) {
      throw InputError(error.what(), {name});
    }
  };
  run_jobs({[&] { plan(sampler_a, a, options.name_a); }, [&] { plan(sampler_b, b, options.name_b); }}, threads);
  std::optional<SurfaceDistance> to_a, to_b;
  run_jobs({[&] { to_b.emplace(b); }, [&] { to_a.emplace(a); }}, threads);

  HausdorffResult result;
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 low{inf, inf, inf}, high{-inf, -inf, -inf};
  extend_box(a, low, high);
  extend_box(b, low, high);
  result.bbox_diagonal = norm(high - low);
  const double largest = std::max(
      {std::abs(low.x), std::abs(low.y), std::abs(low.z), std::abs(high.x), std::abs(high.y), std::abs(high.z)});
  result.resolution = 64.0 * std::numeric_limits<double>::epsilon() * largest;
  result.area_a = sampler_a->area();
  result.area_b = sampler_b->area();
  if (options.with_per_vertex) result.per_vertex_a.assign(a.points.size(), 0.0);

  std::array<Direction, 2> directions = {
      Direction{a, *sampler_a, *to_b, options.with_per_vertex ? &result.per_vertex_a : nullptr, {}},
      Direction{b, *sampler_b, *to_a, nullptr, {}}};
  for (auto& direction : directions) direction.chunks.resize(direction.sampler.n_chunks());
  const double resolution = result.resolution;
  auto distance = [resolution](const SurfaceDistance& to, const Vec3& p, std::optional<Vec3>& hint) {
    const double d = std::sqrt(to.squared_distance(p, hint));
    return d <= resolution ? 0.0 : d;
  };

  // Both directions' chunks in one pool. A chunk's samples and its search hints depend on the chunk
  // alone, so whichever thread takes it computes the same sums.
  const std::size_t n_a = directions[0].chunks.size(), n_total = n_a + directions[1].chunks.size();
  std::atomic<std::size_t> next{0}, finished{0};
  auto work = [&](bool draws) {  // only the calling thread draws: Progress is not thread-safe
    std::vector<SurfaceSample> samples;
    for (std::size_t task = next++; task < n_total; task = next++) {
      Direction& direction = directions[task < n_a ? 0 : 1];
      const std::size_t chunk = task < n_a ? task : task - n_a;
      direction.sampler.chunk(chunk, samples);
      Sums sums;
      std::optional<Vec3> hint;
      for (const SurfaceSample& s : samples) {
        const double d = distance(direction.to, s.point, hint);
        sums.max = std::max(sums.max, d);
        if (s.kind == SampleKind::vertex) {
          sums.vertex_max = std::max(sums.vertex_max, d);
          if (direction.per_vertex) (*direction.per_vertex)[static_cast<std::size_t>(s.element)] = d;
        }
        sums.weight += s.weight;
        sums.weighted += s.weight * d;
        sums.weighted_squares += s.weight * d * d;
      }
      direction.chunks[chunk] = sums;
      const std::size_t count = ++finished;
      if (draws) progress.update(count, n_total);
    }
  };
  const std::size_t n_threads = std::min<std::size_t>(static_cast<std::size_t>(threads), n_total);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n_threads; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& thread : pool) thread.join();

  if (options.with_per_vertex) {
    // Vertices no triangle uses are no samples, but the per-vertex output still gives their distance.
    std::vector<char> is_used(a.points.size(), 0);
    for (const auto& t : a.triangles)
      for (int v : t) is_used[static_cast<std::size_t>(v)] = 1;
    std::optional<Vec3> hint;
    for (std::size_t v = 0; v < a.points.size(); ++v)
      if (!is_used[v] && is_finite(a.points[v])) result.per_vertex_a[v] = distance(*to_b, a.points[v], hint);
  }

  result.samples_a = sampler_a->n_samples();
  result.samples_b = sampler_b->n_samples();
  result.a_to_b = directions[0].stats();
  result.b_to_a = directions[1].stats();
  result.vertex_max_a_to_b = directions[0].sum().vertex_max;
  result.vertex_max_b_to_a = directions[1].sum().vertex_max;
  result.symmetric = {std::max(result.a_to_b.max, result.b_to_a.max), std::max(result.a_to_b.mean, result.b_to_a.mean),
                      std::max(result.a_to_b.rms, result.b_to_a.rms)};
  progress(1.0);
  return result;
}

}  // namespace core
