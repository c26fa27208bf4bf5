#pragma once
//! \file Metro's surface distance (Cignoni, Rocchini, Scopigno 1998; thesis eqs. 4.3-4.7): samples of
//! one surface (its vertices, points on its edges, area-uniform points on its faces), each one's
//! exact distance to the closest point of the other surface's triangles, in both directions.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct DistanceStats {
  double max = 0;   //!< mm
  double mean = 0;  //!< area-weighted, mm
  double rms = 0;   //!< area-weighted, mm
};

struct HausdorffOptions {
  std::size_t samples = 0;  //!< per direction; 0 = max(100000, 10 x faces of the sampled surface)
  std::uint64_t seed = 1;   //!< same seed, same samples, same result
  int threads = 1;          //!< results do not depend on it
  bool with_per_vertex = false;  //!< fill HausdorffResult::per_vertex_a
};

struct HausdorffResult {
  std::size_t samples_a = 0, samples_b = 0;
  DistanceStats a_to_b;     //!< distances of A's samples to B
  DistanceStats b_to_a;
  DistanceStats symmetric;  //!< the larger of the two directions, statistic by statistic
  double bbox_diagonal = 0;  //!< of A and B together, mm
  std::vector<double> per_vertex_a;  //!< distance of each vertex of A to B, when asked
};

//! \throw InputError if either surface has no triangles
HausdorffResult hausdorff(const SurfaceMesh& a, const SurfaceMesh& b, const HausdorffOptions& options = {},
                          Progress progress = {});

}  // namespace core
