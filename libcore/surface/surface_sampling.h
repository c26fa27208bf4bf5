#pragma once
//! \file Metro's samples of a triangle surface (Cignoni, Rocchini, Scopigno 1998): every vertex, evenly
//! spaced points on every edge, and area-uniform random points on every face, for estimating the
//! distance from one surface to another (hausdorff.h) as a maximum and as area integrals.
//!
//! How N samples are spread (N = SamplingOptions::samples, raised to vertices + faces when smaller):
//! - vertices: each vertex used by a triangle, once (isolated vertices are not on the surface);
//! - edges: a tenth of the rest, rounded down (Metro's edge-to-face ratio; less if the faces need it
//!   for their one sample each), spread over the undirected edges in proportion to their length; an
//!   edge with n samples gets the points j / (n + 1), j = 1..n, of the way from its lower- to its
//!   higher-numbered vertex (Metro's SampleEdge);
//! - faces: the remainder, one per face plus the rest in proportion to area; each point is uniform on
//!   its triangle (two uniform numbers folded into the lower half of the unit square, Metro's
//!   Monte Carlo scheme).
//! Proportional shares are cumulative: the items up to k get floor(total x length-or-area up to k /
//! length-or-area of all), so the counts add up exactly and depend on nothing but the mesh.
//!
//! Weights: a face sample stands for the area (area of its face) / (samples on that face), so the
//! weights of a face add up to its area and the weighted mean of a function over the face samples is
//! an unbiased estimate of its mean over the surface. Vertex and edge samples stand for no area
//! (weight 0): they count in maxima only, where creases and corners decide.
//!
//! Randomness: std::mt19937_64, one generator per chunk of faces, seeded from (seed, chunk index);
//! uniform numbers are the top 53 bits of its output, so the samples are the same on every platform
//! and whatever threads consume the chunks.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

enum class SampleKind : std::uint8_t { vertex, edge, face };

struct SurfaceSample {
  Vec3 point;         //!< mm
  double weight = 0;  //!< area it stands for, mm^2 (0 for vertex and edge samples)
  int element = -1;   //!< its vertex, edge (index in SurfaceSampler::edges()) or face
  SampleKind kind = SampleKind::face;
};

struct SamplingOptions {
  std::size_t samples = 0;  //!< total wanted; 0 = max(100000, 10 x faces); raised to vertices + faces
  std::uint64_t seed = 1;   //!< same seed, same samples
};

//! The plan of the samples of one surface, produced chunk by chunk (chunks can be generated in any
//! order and concurrently; each always holds the same samples).
class SurfaceSampler {
 public:
  //! \pre the mesh outlives the sampler
  //! \throw InputError if the surface has no triangles, a triangle refers to a vertex that does not
  //!   exist, a vertex of a triangle has a NaN or infinite coordinate, or the total area is 0
  SurfaceSampler(const SurfaceMesh& mesh, const SamplingOptions& options);

  std::size_t n_samples() const { return n_vertex_samples() + n_edge_samples_ + n_face_samples_; }
  std::size_t n_vertex_samples() const { return vertices_.size(); }
  std::size_t n_edge_samples() const { return n_edge_samples_; }
  std::size_t n_face_samples() const { return n_face_samples_; }
  double area() const { return area_; }  //!< mm^2

  //! Undirected edges {lo, hi}, lo < hi, sorted: the `element` of edge samples indexes this.
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }
  //! Samples on face f, and on edge e.
  int face_samples(std::size_t f) const { return face_counts_[f]; }
  int edge_samples(std::size_t e) const { return edge_counts_[e]; }

  std::size_t n_chunks() const { return n_vertex_chunks_ + n_edge_chunks_ + n_face_chunks_; }
  //! Replaces `out` by the samples of chunk i (vertex chunks first, then edges, then faces).
  void chunk(std::size_t i, std::vector<SurfaceSample>& out) const;

 private:
  const SurfaceMesh& mesh_;
  std::uint64_t seed_;
  std::vector<int> vertices_;  // vertices used by a triangle, ascending
  std::vector<std::array<int, 2>> edges_;
  std::vector<int> edge_counts_, face_counts_;
  std::vector<double> face_areas_;
  std::size_t n_edge_samples_ = 0, n_face_samples_ = 0;
  std::size_t n_vertex_chunks_ = 0, n_edge_chunks_ = 0, n_face_chunks_ = 0;
  double area_ = 0;
};

//! Every sample of `mesh`, chunk after chunk (vertices, edges, faces).
//! \throw InputError as SurfaceSampler
std::vector<SurfaceSample> sample_surface(const SurfaceMesh& mesh, const SamplingOptions& options = {});

}  // namespace core
