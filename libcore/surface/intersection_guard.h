#pragma once
//! \file Smoothing and decimation that create no self-intersection: after the step, the faces are
//! tested (self_intersections.h, exact predicates), and where two faces intersect that did not
//! before, the step is undone there and the rest kept.
//!
//! - Smoothing keeps the connectivity: the vertices of every new intersecting pair go back to
//!   their positions before smoothing, and the test is repeated until no new pair is left (each
//!   round restores at least one vertex, so it ends; it may end at the input).
//! - Decimation changes the connectivity: the input vertices near each new intersecting pair
//!   (within a radius that doubles each round, from two mean edge lengths) are locked and the
//!   decimation is run again from the input, until no new pair is left or `max_rounds` is reached.
//! Pairs the input had already are not counted as new (they are the input's; surfrepair removes them).

#include <array>
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "libcore/cli/progress.h"
#include "libcore/geometry/vec3.h"
#include "libcore/surface/decimate.h"
#include "libcore/surface/surface_mesh.h"

namespace core {

struct IntersectionGuard {
  //! intersecting pairs of the input (restore_intersecting without them: those still there after)
  std::size_t input_pairs = 0;
  std::size_t created_pairs = 0;  //!< new pairs the step made at first
  std::size_t rounds = 0;         //!< undo rounds run
  //! vertices where the step was undone: put back (smoothing), or locked in the input (decimation)
  std::size_t undone_vertices = 0;
  std::size_t pairs_left = 0;  //!< new pairs still there at the end (0 unless max_rounds stopped it)
};

//! \brief The guard's counts as the tools report them (their `intersections` block).
nlohmann::json to_json(const IntersectionGuard& guard);

//! \brief Every intersecting pair of faces (a < b, sorted), degenerate faces left out (the rule of
//!   find_self_intersections); `threads` > 1 tests the candidate pairs on threads.
std::vector<std::array<int, 2>> intersecting_face_pairs(const SurfaceMesh& mesh, int threads = 1);

//! \brief restore_intersecting() with the input's pairs known (intersecting_face_pairs of the mesh
//!   with the points `before`), e.g. found on another thread while the step ran.
IntersectionGuard restore_intersecting(SurfaceMesh& mesh, const std::vector<Vec3>& before,
                                       const std::vector<std::array<int, 2>>& input_pairs, int threads = 1);

//! \brief Puts back to `before` the vertices of every pair of faces of `mesh` that intersect now and
//!   did not with the points `before` (see the file comment). The input is not searched as a
//!   whole: each pair found now is tested with the points `before`, so `input_pairs` counts the
//!   input's pairs that are still there.
//! \pre `mesh` has the faces it had with `before` as its points
IntersectionGuard restore_intersecting(SurfaceMesh& mesh, const std::vector<Vec3>& before, int threads = 1);

//! \brief decimate(), undone where it made faces intersect (see the file comment); `result` is
//!   the last run's. With `threads` > 1 the input's pairs are found on a thread of their own while
//!   the first decimation runs.
IntersectionGuard decimate_without_intersections(SurfaceMesh& mesh, const DecimateParams& params,
                                                 DecimateResult& result, int threads = 1, int max_rounds = 6,
                                                 Progress progress = {});

}  // namespace core
