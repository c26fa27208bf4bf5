#pragma once
//! \file Internal to vol2tet's mesher: the labelling function CGAL's domain sees, and the voxel
//! strengths that make it keep the voxel volume of thin labels.
//!
//! The label at a point is the one with the largest strength-weighted trilinear vote of the 8 voxels
//! around it. With every strength 1 that is the 0.5 level of trilinear indicators: exact on flat faces
//! and one-voxel sheets, but it cuts every convex voxel edge and corner (a one-voxel vessel keeps 61%
//! of its cross-section, a lone voxel 25%). A thin voxel's strength grows with its convex edges, so
//! that the level set keeps the voxels' volume: see voxel_strengths().

#include <cstdint>
#include <vector>

#include "libcore/geometry/vec3.h"
#include "libcore/tetmesh/label_mesh_cgal.h"

namespace core::detail {

//! The subdomain CGAL's labelled-image domain sees at a local point: of the labels at the 8 voxels
//! around it, the one whose vote (trilinear weight times the voxel's strength; 1 where
//! LabelBlock::strength is empty or 0) is largest (first in corner order on ties); 0 outside.
int subdomain_at(const LabelBlock& block, const Vec3& local);

//! The strength of a voxel with `convex_edges` convex edges (see voxel_strengths()), 0..12: 1 plus
//! `gain` times the excess that keeps the enclosed volume exact.
double strength_of(int convex_edges, double gain = 1);

}  // namespace core::detail

namespace core::label_stages {

//! \brief A code per voxel for LabelBlock::strength: its number of convex edges, the sum over the
//!   three pairs of axes of (6-neighbours of another subdomain along one) x (along the other): 0
//!   inside, on a flat face and in a one-voxel sheet, 1 on an edge or in a two-voxel vessel, 3 at a
//!   corner, 4 in a one-voxel vessel, 8 at its end, 12 for a lone voxel. Only thin voxels (no interior
//!   voxel of their subdomain in the 3x3x3 cube around) of labels with at least `min_thin_fraction`
//!   of their voxels thin get a code; everything else, the background and the block's outer layer
//!   keep 0. With `with_crevices`, thin background voxels (a crevice or pit one or two voxels wide)
//!   that are 6-neighbours of a coded labelled voxel get their own code the
//!   same way, and so do such background voxels with labels on both sides along two axes or three
//!   (a pit or hole one voxel wide, open background above it or not): the strengthened walls of a
//!   crevice or pit between thin parts would otherwise push it shut (the frog's blood and nerve:
//!   their surfaces up to 1.06 mm from their marching-cubes surfaces where a one-voxel crevice
//!   ends; the nerve 1.03 mm at a pit in a sheet's top).
std::vector<std::uint8_t> voxel_strengths(const detail::LabelBlock& b, double min_thin_fraction,
                                          bool with_crevices = true);

}  // namespace core::label_stages
