#pragma once
//! \file Writing an image volume as a DICOM series (through GDCM): one MR Image Storage file per
//! slice, explicit VR little endian, 16-bit unsigned stored values with RescaleSlope/Intercept.
//! Meant for synthetic data (the phantom): the only patient attributes written are PatientName and
//! PatientID, both the caller's synthetic name. UIDs are "2.25." + a hash of the voxels and the
//! geometry, so the same volume gives the same files byte for byte.

#include <string>

#include "libcore/volume/dense_volume.h"

namespace formats {

struct DicomWriteOptions {
  std::string patient_name = "PHANTOM";  //!< PatientName and PatientID: synthetic, never a person's
  std::string series_description;        //!< SeriesDescription; default the volume's "series_description"
  std::string provenance;                //!< "medmesh X.Y.Z: TOOL ARGS..." (DerivationDescription)
};

//! Writes `volume` (kind image) into the folder `folder` as files IM0001.dcm... (slice k of the
//! volume = file k + 1, InstanceNumber k + 1). Geometry: ImageOrientationPatient from direction
//! columns 0 and 1, ImagePositionPatient of voxel (0, 0, k), PixelSpacing = spacing j \ spacing i,
//! SliceThickness and SpacingBetweenSlices = spacing k. Values are stored exactly (slope 1,
//! intercept 0) when they are whole numbers in 0..65535, otherwise mapped linearly onto 0..65535.
//! The folder appears whole or not at all: files go into a temporary folder beside it, renamed
//! into place at the end (a previous folder of that name is replaced only then).
//! \throw core::UsageError for a labels volume; core::OutputError when a file cannot be written
void write_dicom_series(const core::DenseVolume& volume, const std::string& folder, const DicomWriteOptions& options);

}  // namespace formats
