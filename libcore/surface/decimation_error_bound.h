#pragma once
//! \file The `max_error` bound of decimation (internal to decimate*.cpp): a symmetric Hausdorff
//! bound between the input and the decimated surface, kept as an invariant of every local operation.
//!
//! Every input face is owned by one current face (at the start, by itself). An operation that
//! replaces some current faces by new ones is allowed only when
//! - every input face owned by a replaced face lies within D of one new face, and
//! - every new face lies within D of the input faces owned by the replaced ones;
//! the owned input faces then pass to the new faces. Faces outside the operation do not change, so
//! both directions stay within D for the whole surface.
//!
//! "Triangle s lies within D of triangle t" is tested by convexity: the distance to a triangle is a
//! convex function, so if the three corners of s are within D of t, all of s is. A triangle longer
//! than D is cut into k x k similar pieces (k = ceil(longest edge / D), at most 8), each of which
//! must lie within D of one triangle of the other side. The test can thus refuse an operation that
//! was within D (near creases, or when the nearest input face is owned elsewhere), never accept one
//! that is not, up to floating-point rounding.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/surface/surface_mesh.h"

namespace core::decimation {

using Triangle = std::array<Vec3, 3>;

class ErrorBound {
 public:
  //! Face ids of the decimation mesh start as the input's face indices.
  ErrorBound(const SurfaceMesh& input, double max_error);

  //! Whether replacing the current faces `old_faces` by triangles `new_faces` keeps the bound.
  //! Remembers the answer's assignment for commit().
  bool allows(const std::vector<int>& old_faces, const std::vector<Triangle>& new_faces);
  //! Applies the last allowed operation: `new_ids[i]` is the face id `new_faces[i]` was given.
  void commit(const std::vector<int>& new_ids);

 private:
  bool covers_input_face(int input_face, const std::vector<Triangle>& new_faces, int* owner);
  bool is_covered_by_input(const Triangle& t, const std::vector<int>& candidates);

  std::vector<Vec3> points_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<Vec3> centre_;     // per input face: centre of its bounding sphere
  std::vector<double> radius_;   // and its radius
  double d_, d2_;
  std::vector<std::vector<int>> owned_;  // current face id -> input faces it owns

  // The last allowed operation.
  std::vector<int> pending_old_;
  std::vector<int> pending_inputs_;
  std::vector<int> pending_owner_;  // index into the new faces
  // Scratch.
  std::vector<int> candidates_;
  std::vector<Vec3> grid_;
  std::vector<std::uint64_t> masks_;
  std::vector<std::uint8_t> piece_ok_;
};

}  // namespace core::decimation
