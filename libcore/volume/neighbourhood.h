#pragma once
//! \file Which voxels touch: 3-D connectivity of the segmentation steps (6: neighbours across faces,
//! 18: also across edges, 26: also across corners).

namespace core {

enum class Connectivity3D { faces = 6, edges = 18, corners = 26 };

//! \throw UsageError unless `n` is 6, 18 or 26
Connectivity3D connectivity_3d(int n);

}  // namespace core
