#pragma once
//! \file A sparse Volume built slab by slab, as readers deliver slices: the memory of a read is the
//! stored values in their own type plus one slab, never a dense copy of the whole extent. An empty
//! (all 0) slab costs nothing; a reader that knows a slab is empty need not even hand it over.
//!
//! Slabs are whole k-slices (i fastest, then j), `slab_depth` slices deep and starting at multiples of
//! it (the last may be thinner): each slab then fills whole OpenVDB leaves of its own, so a slab is
//! stored exactly as Volume::from_dense would store the same values (0 not stored, uniform 8^3 blocks
//! as tiles).
//!
//! The values are kept 8^3 block by block without OpenVDB's per-leaf bookkeeping (leaf_store.h): the
//! Volume that finish() makes builds its grid when something first asks for it, and the .vdb writer
//! streams the blocks without building it (a 16-bit CT then costs 1.0x its dense size, not 1.14x).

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

  //! An empty volume of `geometry` (every voxel 0) of `kind`, to be filled with add_slab: int32
  //! labels, or a float32 image.
  //! \throw InputError when the geometry is singular or not finite
  VolumeBuilder(const GridGeometry& geometry, VolumeKind kind);
  //! The same with the value type to store: int32 for labels; float32, int16, uint16 or uint8 for an
  //! image (a reader's choice from the values its header declares). An integer image widens by
  //! itself when a slab holds a value its type does not (to the narrowest integer type that holds
  //! both, else float32), so the volume is always exact; a reader may then guess int16 for integer
  //! data whose declared range is wider than its values usually are (a CT's 16 stored bits).
  //! \throw std::logic_error when `type` does not suit `kind`
  VolumeBuilder(const GridGeometry& geometry, VolumeKind kind, ValueType type);
  ~VolumeBuilder();
  VolumeBuilder(const VolumeBuilder&) = delete;
  VolumeBuilder& operator=(const VolumeBuilder&) = delete;

  VolumeKind kind() const;
  //! The type the values are stored in so far (an image may still widen).
  ValueType value_type() const;
  const GridGeometry& geometry() const;

  //! Stores slices [k0, k0 + depth) from `values` (size[0] * size[1] * depth values, i fastest).
  //! Float slabs go into an image of any value type (it widens as needed), int32 slabs into labels.
  //! \pre kind() is image (float) or labels (int32); k0 is a multiple of slab_depth; depth is
  //! slab_depth, or less for the last slab; the slab was not added before
  //! \throw std::logic_error when a precondition does not hold
  void add_slab(int k0, int depth, const float* values);
  void add_slab(int k0, int depth, const std::int32_t* values);

  //! Turns what was stored so far into an image of `type` (widened if a label does not fit it): for a
  //! reader that finds out part way that its integers are not labels. Leaf by leaf: costs one leaf
  //! beside the grid. \pre `type` is not int32
  void make_image(ValueType type = ValueType::float32);

  //! Sets every voxel of slices [k0, k1) to `value` (the slices must not have been added); an image
  //! widens if its type does not hold `value`.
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

//! An integer image as a float32 image (exact: the same voxels and values); any other volume as it is.
//! For a caller that needs floats, or files that every OpenVDB program reads.
Volume as_float32(Volume volume);

}  // namespace core
