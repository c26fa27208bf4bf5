#pragma once
//! \file The two decimation methods on the internal mesh (see decimate.h for what they do); called
//! by decimate(), which checks the parameters and the input and builds the result.

#include <cstddef>

#include "libcore/cli/progress.h"
#include "libcore/surface/decimate.h"
#include "libcore/surface/decimation_error_bound.h"
#include "libcore/surface/decimation_mesh.h"

namespace core::decimation {

struct MethodStats {
  std::size_t operations = 0;
  std::size_t refused_by_error = 0;
  std::size_t vertex_splits = 0;
  std::size_t junction_removals = 0;  //!< inner vertices of junction curves removed (pro)
};

//! Garland-Heckbert edge collapse until `target_faces` faces remain or no collapse is allowed.
//! \param bound the max_error bound, or nullptr
MethodStats decimate_quadric(Mesh& mesh, std::size_t target_faces, const DecimateParams& params, ErrorBound* bound,
                             const Progress& progress);

//! vtkDecimatePro-style vertex removal until `target_faces` faces remain or no vertex can go.
MethodStats decimate_pro(Mesh& mesh, std::size_t target_faces, const DecimateParams& params, ErrorBound* bound,
                         const Progress& progress);

}  // namespace core::decimation
