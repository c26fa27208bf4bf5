#pragma once
//! \file Internal to vol2tet's mesher: 6-connected components of a label block.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "libcore/tetmesh/label_mesh_cgal.h"

namespace core::label_stages {

//! 6-connected parts of equal subdomain: of the labels (the background's voxels get id -1), or of
//! the background alone (the labels' get -1). Cavities are the background's parts other than the
//! one holding voxel 0: the margin is all background, so that part is the outside. Their surfaces
//! get seeds as the components' do: otherwise no ray finds them and Mesh_3 may fill them (a 43 mm^3
//! hole of the demo phantom's liver, whose marching-cubes surface has it as a second shell).
struct Components {
  std::vector<std::int32_t> id;  //!< per voxel, -1 = not of this kind
  std::vector<int> subdomain;
  std::vector<std::size_t> voxels;
  std::vector<std::array<double, 3>> index_sum;
  std::vector<std::size_t> deepest;  //!< voxel offset with the largest distance to a boundary voxel
  std::vector<std::int32_t> depth;   //!< its squared distance (-1 until measured)
};

Components find_components(const detail::LabelBlock& b, bool of_background);

//! \brief Sets the voxels of components of fewer than `min_component` voxels to background.
//! \return per component, whether it was dropped
std::vector<bool> drop_small_components(detail::LabelBlock& b, const Components& c, std::size_t min_component);

}  // namespace core::label_stages
