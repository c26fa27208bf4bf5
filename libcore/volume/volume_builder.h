#pragma once
//! \file A sparse Volume built slab by slab, as readers deliver slices: the memory of a read is the
//! sparse grid plus one slab, never a dense copy of the whole extent. An empty (all 0) slab costs
//! nothing; a reader that knows a slab is empty need not even hand it over.
//!
//! Slabs are whole k-slices (i fastest, then j), `slab_depth` slices deep and starting at multiples of
//! it (the last may be thinner): each slab then fills whole OpenVDB leaves of its own, so a slab is
//! stored exactly as Volume::from_dense would store the same values (0 not stored, uniform 8^3 blocks
//! as tiles).

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "libcore/volume/crop.h"
#include "libcore/volume/volume.h"

namespace core {

class VolumeBuilder {
 public:
  //! Slices per slab: the depth of an OpenVDB leaf node.
  static constexpr int slab_depth = 8;

  //! An empty volume of `geometry` (every voxel 0) of `kind`, to be filled with add_slab.
  //! \throw InputError when the geometry is singular or not finite
  VolumeBuilder(const GridGeometry& geometry, VolumeKind kind);
  ~VolumeBuilder();
  VolumeBuilder(const VolumeBuilder&) = delete;
  VolumeBuilder& operator=(const VolumeBuilder&) = delete;

  VolumeKind kind() const;
  const GridGeometry& geometry() const;

  //! Stores slices [k0, k0 + depth) from `values` (size[0] * size[1] * depth values, i fastest).
  //! \pre kind() is image (float) or labels (int32); k0 is a multiple of slab_depth; depth is
  //! slab_depth, or less for the last slab; the slab was not added before
  //! \throw std::logic_error when a precondition does not hold
  void add_slab(int k0, int depth, const float* values);
  void add_slab(int k0, int depth, const std::int32_t* values);

  //! Turns what was stored so far into an image (each label as a float): for a reader that finds
  //! out part way that its integers are not labels. Leaf by leaf: costs one leaf beside the grid.
  void make_image();

  //! Sets every voxel of slices [k0, k1) to `value` (the slices must not have been added).
  void fill_slices(int k0, int k1, double value);

  //! The volume, with `metadata`; the builder is empty afterwards.
  Volume finish(std::map<std::string, std::string> metadata);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! `volume` as `kind`: labels become floats; an image becomes labels when every stored value is a
//! whole int32 number. Returns `volume` itself when it is of `kind` already.
//! \throw InputError naming `path` and the voxel when an image value is no int32 label
Volume converted(Volume volume, VolumeKind kind, const std::string& path);

}  // namespace core
