#pragma once
//! \file Metro's surface distance (Cignoni, Rocchini, Scopigno 1998; thesis eqs. 4.3-4.7): samples of
//! one surface (its vertices, points on its edges, area-uniform points on its faces), each one's
//! exact distance to the closest point of the other surface's triangles, in both directions.
//!
//! With e(p, B) = min over q in B of |p - q| (eq. 4.3), A -> B is
//! - max:  the largest e over all samples of A (vertices, edges, faces): eq. 4.4, from below;
//! - mean: sum w_i e(p_i, B) / sum w_i over A's face samples, w_i the area each stands for
//!   (surface_sampling.h): an unbiased estimate of (1 / |A|) integral over A of e (eq. 4.5);
//! - rms:  sqrt(sum w_i e^2 / sum w_i), the same for eq. 4.6.
//! Vertex and edge samples stand for no area, so they enter the max only. (Metro averages all its
//! samples with equal weight, which counts vertices and edges as if they were area.)
//! The symmetric values are the larger of the two directions, statistic by statistic (eq. 4.7).
//!
//! Distances at or below HausdorffResult::resolution (64 units in the last place of the largest
//! coordinate) are rounding noise of the sample points themselves and are reported as exactly 0,
//! so a surface against itself, or against a refinement of itself, gives 0.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct DistanceStats {
  double max = 0;   //!< mm
  double mean = 0;  //!< area-weighted, mm
  double rms = 0;   //!< area-weighted, mm
  Vec3 max_at;      //!< the sample at the max (the first one in sampling order), mm: where the surfaces part most
};

struct HausdorffOptions {
  std::size_t samples = 0;                 //!< per direction; 0 = max(100000, 10 x faces of the sampled surface)
  std::uint64_t seed = 1;                  //!< same seed, same samples, same result
  int threads = 1;                         //!< results do not depend on it
  bool with_per_vertex = false;            //!< fill HausdorffResult::per_vertex_a
  std::string name_a = "A", name_b = "B";  //!< how errors name the surfaces (e.g. their file names)
};

struct HausdorffResult {
  std::size_t samples_a = 0, samples_b = 0;  //!< samples actually taken (see surface_sampling.h)
  DistanceStats a_to_b;                      //!< distances of A's samples to B
  DistanceStats b_to_a;
  DistanceStats symmetric;           //!< the larger of the two directions, statistic by statistic
  double bbox_diagonal = 0;          //!< of A and B together, mm
  std::vector<double> per_vertex_a;  //!< distance of each vertex of A to B, when asked
  double vertex_max_a_to_b = 0;      //!< largest distance of a vertex of A (used by a triangle) to B, mm
  double vertex_max_b_to_a = 0;      //!< the same for B's vertices to A
  double area_a = 0, area_b = 0;     //!< mm^2
  double resolution = 0;             //!< distances up to this are reported as 0, mm
};

//! \brief Metro's distance between surfaces `a` and `b` (see the file comment), both directions.
//! Both surfaces get an AABB tree (CGAL's) of their triangles, built concurrently; all samples of
//! both directions are then measured by `options.threads` threads, chunk by chunk.
//! Cost: O((F_a + F_b) log F) to build, about 1 us per sample to measure; memory about 150 bytes
//! per triangle of both surfaces.
//! \pre `options.threads` >= 1 (values below count as 1)
//! \throw InputError if either surface has no triangles or zero area, refers to a vertex that does
//!   not exist, or has a vertex with a NaN or infinite coordinate; located at its name_a / name_b
//! \bug The max is a sampled maximum: it can only miss the true Hausdorff distance, from below, by at
//!   most the distance from the farthest point of the surface to its nearest sample (e is
//!   1-Lipschitz); vertex and edge samples catch the common case of a peak at a corner or crease.
HausdorffResult hausdorff(const SurfaceMesh& a, const SurfaceMesh& b, const HausdorffOptions& options = {},
                          Progress progress = {});

}  // namespace core
