#pragma once
//! \file Options shared by the image readers (NIfTI, MetaImage, NRRD): which kind of volume to
//! deliver, the size limit, the frame of a 4-D input.

#include <cstddef>

namespace formats {

//! What the caller wants a reader to deliver.
enum class KindRequest {
  automatic,  //!< labels for integer data with few distinct values (at most 128, all >= 0), or when
              //!< the format says so (NIfTI intent "label", .seg.nrrd); otherwise image
  image,      //!< always an image (the values after rescaling)
  labels,     //!< always labels; non-integer or out-of-int32 values are an error
};

//! Options every image reader takes.
struct VolumeReadOptions {
  KindRequest kind = KindRequest::automatic;
  std::size_t max_voxels = std::size_t(1) << 31;  //!< refuse larger volumes before allocating
  int frame = -1;  //!< 4-D inputs: the 0-based frame to read; -1 = the input must hold one frame
  //! Images as float32 whatever the data. Otherwise 8- and 16-bit integer data (after a whole
  //! rescaling) keep an integer type of their own width (core::ValueType), which costs their own
  //! bytes but which other OpenVDB programs do not read.
  bool is_float_image = false;
};

}  // namespace formats
