// Metro's distance with the AABB tree of closest_point.h (CGAL stays there).
#include "libcore/surface/hausdorff.h"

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
#include "libcore/surface/closest_point.h"
#include "libcore/surface/surface_sampling.h"

namespace core {

namespace {

using SurfaceDistance = ClosestPointTree;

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
  Vec3 max_at;  // the first sample (in chunk order) at the max
  double weight = 0, weighted = 0, weighted_squares = 0;

  void merge(const Sums& other) {
    if (other.max > max) max = other.max, max_at = other.max_at;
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
    return {total.max, total.weighted / total.weight, std::sqrt(total.weighted_squares / total.weight), total.max_at};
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
        if (d > sums.max) sums.max = d, sums.max_at = s.point;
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
                      std::max(result.a_to_b.rms, result.b_to_a.rms),
                      result.a_to_b.max >= result.b_to_a.max ? result.a_to_b.max_at : result.b_to_a.max_at};
  progress(1.0);
  return result;
}

}  // namespace core
