#pragma once
//! \file A box of a Volume's voxels copied into a dense array, and a Volume built back from one: how
//! the segmentation steps (volseg) compute on a sparse volume. They work on the box that holds the
//! stored voxels (plus the margin the step needs), never on the whole extent when it is not needed.
//!
//! Voxels of a box outside the volume's extent [0, size) read as background (0): around the extent
//! lies background, so a box may reach past it (a morphological closing that dilates past the border).
//! Building a volume back keeps only the block's voxels inside the extent.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "libcore/volume/volume.h"

namespace core {

//! Voxel indices first..last on each axis, both ends included; empty when last < first on an axis.
struct IndexBox {
  std::array<int, 3> first{0, 0, 0};
  std::array<int, 3> last{-1, -1, -1};

  bool is_empty() const { return last[0] < first[0] || last[1] < first[1] || last[2] < first[2]; }
  int size(std::size_t axis) const { return is_empty() ? 0 : last[axis] - first[axis] + 1; }
  std::size_t voxel_count() const {
    return static_cast<std::size_t>(size(0)) * static_cast<std::size_t>(size(1)) * static_cast<std::size_t>(size(2));
  }
  //! The box grown by margin[a] voxels on both sides of axis a (an empty box stays empty).
  IndexBox grown(const std::array<int, 3>& margin) const;
  IndexBox grown(int margin) const { return grown({margin, margin, margin}); }
  //! The part of the box inside [0, size) of `geometry`.
  IndexBox clipped(const GridGeometry& geometry) const;
  bool operator==(const IndexBox& other) const { return first == other.first && last == other.last; }
};

//! The whole extent [0, size) of `geometry`.
IndexBox extent_box(const GridGeometry& geometry);
//! The smallest box holding every stored (non-background) voxel; empty when none is stored.
IndexBox stored_bounds(const Volume& volume);

//! An allocator whose resize() leaves new values uninitialised: blocks are filled right after they
//! are sized, and zeroing hundreds of megabytes first would cost as much as the work.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

//! Voxel values of a block; resize() does not initialise them (assign() does).
template <class T>
using BlockValues = std::vector<T, UninitializedAllocator<T>>;

//! Values over a box, i fastest, then j, then k.
template <class T>
struct DenseBlock {
  IndexBox box;
  BlockValues<T> values;

  //! Offset of voxel (i, j, k) (absolute indices, inside the box) in `values`.
  std::size_t at(int i, int j, int k) const {
    return static_cast<std::size_t>(i - box.first[0]) +
           static_cast<std::size_t>(box.size(0)) *
               (static_cast<std::size_t>(j - box.first[1]) +
                static_cast<std::size_t>(box.size(1)) * static_cast<std::size_t>(k - box.first[2]));
  }
};

//! \brief Calls use(slab) for consecutive slabs of `box` along k, `depth` slices each (the last may be
//!   thinner), through one reused buffer: a large box costs the memory of one slab.
//! \throw std::logic_error when the volume's kind does not match the type
void for_each_slab(const Volume& volume, const IndexBox& box, int depth,
                   const std::function<void(const DenseBlock<float>&)>& use);
void for_each_slab(const Volume& volume, const IndexBox& box, int depth,
                   const std::function<void(const DenseBlock<std::int32_t>&)>& use);

//! The voxels of `box` of an image volume (0 outside the extent and where nothing is stored).
//! \throw std::logic_error when `volume` holds labels
DenseBlock<float> read_image_block(const Volume& volume, const IndexBox& box);
//! The same for a labels volume. \throw std::logic_error when `volume` holds an image
DenseBlock<std::int32_t> read_label_block(const Volume& volume, const IndexBox& box);

//! An image volume of `geometry` whose stored voxels are the non-zero values of `block` inside the
//! extent (nothing is stored outside the block), with `metadata`.
Volume image_from_block(const DenseBlock<float>& block, const GridGeometry& geometry,
                        std::map<std::string, std::string> metadata);
//! The same for labels.
Volume labels_from_block(const DenseBlock<std::int32_t>& block, const GridGeometry& geometry,
                         std::map<std::string, std::string> metadata);

//! Sets the voxels at `voxels` (absolute indices inside the extent) to `value` in place; 0 makes them
//! background. For a few changes, cheaper than rebuilding the volume from a block.
//! \pre `value` is a whole number when `volume` holds labels
void set_voxels(Volume& volume, const std::vector<std::array<int, 3>>& voxels, double value);

//! Whether the volume is a mask as --label/--threshold make it: an image whose stored voxels are all
//! 255 (an empty image counts).
bool is_mask(const Volume& volume);

}  // namespace core
