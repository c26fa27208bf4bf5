#pragma once
//! \file Internal to vol2tet's mesher: parts 1-2 voxels thick, where the surface is sampled finer.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/tetmesh/label_stages/components.h"

namespace core::label_stages {

//! Subdomains with at least this fraction of their voxels in thin parts are thin labels (vessels,
//! nerves), sampled at the finest size there (the frog's blood and nerve: 24% and 23%; its other
//! labels 1-8%).
constexpr double kThinLabelFraction = 0.15;

struct ThinParts {
  std::vector<std::uint8_t> is_thin;  //!< per voxel
  std::size_t voxels = 0;
  std::vector<std::size_t> per_subdomain;
  std::vector<bool> is_thin_label;    //!< per subdomain (kThinLabelFraction)
  std::size_t thin_label_voxels = 0;  //!< of `voxels`, those in thin labels
};

//! \brief Local thickness, as a morphological opening from two distance transforms: the interior E
//!   are voxels with no 6-neighbour of another label; a voxel farther than sqrt(3) voxels from E
//!   belongs to a part at most two voxels thick (a sheet, a vessel) that needs finer sizes to be
//!   found. Sets `b.is_fine` around thin parts (kFineThinLabel around those of thin labels, where
//!   the two meet too; kFineThinPart around the others), and each component's deepest voxel (its
//!   seed) in `c`.
ThinParts find_thin_parts(detail::LabelBlock& b, Components& c, std::size_t n_subdomains,
                          const LabelMeshParams& params);

}  // namespace core::label_stages
