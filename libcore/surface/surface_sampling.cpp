#include "libcore/surface/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "libcore/errors.h"
#include "libcore/surface/topology.h"

namespace core {

namespace {

// Items per chunk. Fixed, because the face chunks carry the random streams: changing these changes
// which samples a seed gives (never how many, nor their distribution).
constexpr std::size_t vertex_chunk = 8192;
constexpr std::size_t edge_chunk = 8192;
constexpr std::size_t face_chunk = 2048;

// Metro's n_samples_edge_to_face_ratio: the share of the non-vertex samples that goes to edges.
constexpr double edge_share = 0.1;

std::size_t chunks_of(std::size_t items, std::size_t per_chunk) { return (items + per_chunk - 1) / per_chunk; }

// SplitMix64's finaliser: decorrelates the per-chunk seeds (seed, chunk) before they reach the
// Mersenne Twister, whose state would otherwise start nearly equal for neighbouring chunks.
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in [0, 1) from the top 53 bits: std::uniform_real_distribution is implementation-defined,
// this is the same everywhere.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Counts proportional to `measure` that add up to exactly `total`: item k gets
// floor(total * S_k / S) - floor(total * S_(k-1) / S), S_k the running sum. Rounding is monotone, so
// no count is negative, and S_last == S makes the last floor exactly `total`.
std::vector<int> proportional_counts(const std::vector<double>& measure, std::size_t total) {
  std::vector<int> counts(measure.size(), 0);
  double sum = 0;
  for (double m : measure) sum += m;
  if (total == 0 || !(sum > 0)) return counts;
  const double scale = static_cast<double>(total);
  double running = 0, before = 0;
  for (std::size_t k = 0; k < measure.size(); ++k) {
    running += measure[k];
    const double after = std::floor(scale * (running / sum));
    counts[k] = static_cast<int>(after - before);
    before = after;
  }
  return counts;
}

}  // namespace

SurfaceSampler::SurfaceSampler(const SurfaceMesh& mesh, const SamplingOptions& options)
    : mesh_(mesh), seed_(options.seed) {
  if (mesh.triangles.empty()) throw InputError("surface has no triangles");
  const SurfaceTopology topology(mesh);  // checks the vertex indices
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (topology.is_isolated_vertex(static_cast<int>(v))) continue;
    if (!is_finite(mesh.points[v])) throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate");
    vertices_.push_back(static_cast<int>(v));
  }
  edges_ = topology.edges();

  face_areas_.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.points[static_cast<std::size_t>(t[0])], b = mesh.points[static_cast<std::size_t>(t[1])],
               c = mesh.points[static_cast<std::size_t>(t[2])];
    face_areas_.push_back(0.5 * norm(cross(b - a, c - a)));
    area_ += face_areas_.back();
  }
  if (!(area_ > 0)) throw InputError("surface has zero area (every triangle is degenerate)");

  const std::size_t n_faces = mesh.triangles.size();
  const std::size_t wanted = options.samples > 0 ? options.samples : std::max<std::size_t>(100000, 10 * n_faces);
  const std::size_t total = std::max(wanted, vertices_.size() + n_faces);
  const std::size_t rest = total - vertices_.size();
  n_edge_samples_ = std::min(static_cast<std::size_t>(edge_share * static_cast<double>(rest)), rest - n_faces);
  n_face_samples_ = rest - n_edge_samples_;

  std::vector<double> lengths;
  lengths.reserve(edges_.size());
  for (const auto& e : edges_)
    lengths.push_back(norm(mesh.points[static_cast<std::size_t>(e[1])] - mesh.points[static_cast<std::size_t>(e[0])]));
  edge_counts_ = proportional_counts(lengths, n_edge_samples_);
  face_counts_ = proportional_counts(face_areas_, n_face_samples_ - n_faces);
  for (int& count : face_counts_) ++count;

  n_vertex_chunks_ = chunks_of(vertices_.size(), vertex_chunk);
  n_edge_chunks_ = chunks_of(edges_.size(), edge_chunk);
  n_face_chunks_ = chunks_of(n_faces, face_chunk);
}

void SurfaceSampler::chunk(std::size_t i, std::vector<SurfaceSample>& out) const {
  out.clear();
  const auto& points = mesh_.points;
  auto point = [&](int v) { return points[static_cast<std::size_t>(v)]; };
  if (i < n_vertex_chunks_) {
    const std::size_t begin = i * vertex_chunk, end = std::min(vertices_.size(), begin + vertex_chunk);
    for (std::size_t k = begin; k < end; ++k)
      out.push_back({point(vertices_[k]), 0.0, vertices_[k], SampleKind::vertex});
    return;
  }
  i -= n_vertex_chunks_;
  if (i < n_edge_chunks_) {
    const std::size_t begin = i * edge_chunk, end = std::min(edges_.size(), begin + edge_chunk);
    for (std::size_t e = begin; e < end; ++e) {
      const Vec3 a = point(edges_[e][0]), ab = point(edges_[e][1]) - a;
      const int n = edge_counts_[e];
      for (int j = 1; j <= n; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(n + 1);
        out.push_back({a + t * ab, 0.0, static_cast<int>(e), SampleKind::edge});
      }
    }
    return;
  }
  i -= n_edge_chunks_;
  std::mt19937_64 rng(mix(seed_ + 0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(i) + 1)));
  const std::size_t begin = i * face_chunk, end = std::min(mesh_.triangles.size(), begin + face_chunk);
  for (std::size_t f = begin; f < end; ++f) {
    const auto& t = mesh_.triangles[f];
    const Vec3 a = point(t[0]), ab = point(t[1]) - a, ac = point(t[2]) - a;
    const int n = face_counts_[f];
    const double weight = face_areas_[f] / static_cast<double>(n);
    for (int j = 0; j < n; ++j) {
      double r1 = uniform(rng), r2 = uniform(rng);
      if (r1 + r2 > 1.0) {  // fold the upper triangle of the unit square onto the lower one
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      out.push_back({a + r1 * ab + r2 * ac, weight, static_cast<int>(f), SampleKind::face});
    }
  }
}

std::vector<SurfaceSample> sample_surface(const SurfaceMesh& mesh, const SamplingOptions& options) {
  const SurfaceSampler sampler(mesh, options);
  std::vector<SurfaceSample> all, part;
  all.reserve(sampler.n_samples());
  for (std::size_t i = 0; i < sampler.n_chunks(); ++i) {
    sampler.chunk(i, part);
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

}  // namespace core
