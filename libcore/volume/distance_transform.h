#pragma once
//! \file Exact squared Euclidean distance transform of a binary block, in voxel units (Meijster,
//! Roerdink and Hesselink 2000: three separable passes of lower envelopes of parabolas, in integers).
//! Morphology with a ball uses it: a voxel is within radius R of a set when its squared distance to
//! the set is at most R^2, whatever R, at a cost independent of R.

#include <array>
#include <cstdint>
#include <vector>

namespace core {

//! The squared distance of a voxel with no target voxel in its block.
constexpr std::int32_t no_target = std::int32_t(1) << 30;

//! \brief For every voxel of a block of `size` (i fastest), the squared distance (voxel units) to the
//!   nearest voxel where `is_target` is non-zero, or no_target when there is none.
//! \param threads lines are independent: the result does not depend on it
//! \throw ProcessingError when the block is so large that squared distances could reach no_target
std::vector<std::int32_t> squared_distances(const std::vector<std::uint8_t>& is_target, const std::array<int, 3>& size,
                                            int threads);

}  // namespace core
