#pragma once
//! \file Internal to vol2tet's mesher (label_mesher.cpp): the labels to mesh and their block.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"
#include "libcore/tetmesh/label_mesher.h"
#include "libcore/volume/volume.h"

namespace core::label_stages {

//! The selected labels as subdomains 1..n over the box of their voxels plus a margin of background.
struct Selection {
  detail::LabelBlock block;
  std::array<int, 3> first{0, 0, 0};   //!< volume index of block voxel (0, 0, 0)
  std::vector<std::int32_t> label_of;  //!< subdomain -> label, [0] = 0
  std::vector<std::size_t> voxels;     //!< per subdomain
};

//! \brief The labels to mesh, sorted: those asked for, or every label present; {1} for a mask.
//! \throw InputError for an image that is no mask, no label, a label not present or more than 255
//! \throw UsageError for labels other than 1 of a mask, or a cell size of a label not selected
std::vector<std::int32_t> labels_to_mesh(const Volume& volume, const LabelMeshParams& params, const std::string& name,
                                         bool& is_mask_volume);

//! \brief The block of `labels` (sorted, unique) with a margin, one read of the stored voxels.
//! \throw InputError when no voxel holds a selected label
Selection select_labels(const Volume& volume, const std::vector<std::int32_t>& labels, bool is_mask);

}  // namespace core::label_stages
