#pragma once
//! \file A dense voxel volume as readers deliver it (DICOM, NIfTI, MetaImage, NRRD), before it is
//! stored sparsely in a `.vdb`. Geometry follows the input header exactly: voxel index -> patient or
//! world millimetres.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "libcore/geometry/vec3.h"

namespace core {

//! world = origin + direction * diag(spacing) * (i, j, k), for voxel centres.
struct GridGeometry {
  std::array<int, 3> size{0, 0, 0};            //!< voxels along i, j, k
  std::array<double, 3> spacing{1, 1, 1};      //!< mm between voxel centres along i, j, k
  std::array<double, 3> origin{0, 0, 0};       //!< world position of voxel (0, 0, 0), mm
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  //!< row-major; column c = unit axis c

  std::size_t voxel_count() const {
    return static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(size[2]);
  }
  Vec3 to_world(double i, double j, double k) const {
    const double a = i * spacing[0], b = j * spacing[1], c = k * spacing[2];
    return {origin[0] + direction[0] * a + direction[1] * b + direction[2] * c,
            origin[1] + direction[3] * a + direction[4] * b + direction[5] * c,
            origin[2] + direction[6] * a + direction[7] * b + direction[8] * c};
  }
};

//! `image`: scanner values after rescale slope/intercept; `labels`: integer segmentations.
enum class VolumeKind { image, labels };

struct DenseVolume {
  GridGeometry geometry;
  VolumeKind kind = VolumeKind::image;
  std::vector<float> image;          //!< kind == image: voxel_count() values, i fastest, then j, then k
  std::vector<std::int32_t> labels;  //!< kind == labels: same layout
  //! Non-identifying facts about the source (modality, source format, series description, segment
  //! names "segment.<label>"...). Never patient-identifying data unless the user asked (--keep-phi).
  std::map<std::string, std::string> metadata;

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(geometry.size[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(geometry.size[1]) * static_cast<std::size_t>(k));
  }
};

}  // namespace core
