#pragma once
//! \file DICOM series (through GDCM): finding series in folders, files or a DICOMDIR, and reading one
//! into a DenseVolume with the patient-coordinate geometry. Patient-identifying attributes never
//! leave this module unless the caller lists them in DicomReadOptions::keep_phi.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "libcore/volume/dense_volume.h"

namespace formats {

//! What --list shows of one series: nothing that identifies the patient.
struct DicomSeriesInfo {
  int index = 0;  //!< 1-based position in the scan, stable for the same inputs (series sorted by UID)
  std::string uid;          //!< SeriesInstanceUID
  std::string modality;     //!< CT, MR, SEG...
  std::string description;  //!< SeriesDescription
  std::size_t slices = 0;   //!< files, or frames of a multi-frame object
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{0, 0, 0};  //!< mm; slice spacing from positions
};

struct DicomScan {
  std::vector<DicomSeriesInfo> series;
  std::vector<std::vector<std::string>> files;  //!< per series, the files that hold it
  std::size_t skipped_files = 0;                //!< files that are not DICOM (or hold no image)
};

//! True for a folder, a DICOMDIR, or a file with the "DICM" preamble (or an old ACR-NEMA-style
//! DICOM file GDCM can read).
bool is_dicom_input(const std::string& path);

//! Groups every image of `inputs` (folders searched recursively, files, DICOMDIRs) by
//! SeriesInstanceUID. \throw core::InputError when an input is missing or no DICOM image is found
DicomScan scan_dicom(const std::vector<std::string>& inputs);

struct DicomReadOptions {
  bool is_strict = false;             //!< uneven spacing, missing or duplicated slices are errors
  std::vector<std::string> keep_phi;  //!< attribute keywords the user asked to keep (--keep-phi)
  std::size_t max_voxels = std::size_t(1) << 31;  //!< refuse larger volumes before allocating
};

//! Reads series `index` (1-based, as DicomSeriesInfo::index) of `scan`: slices sorted by position on
//! the slice normal, geometry from ImageOrientationPatient/ImagePositionPatient/PixelSpacing,
//! rescale applied, MONOCHROME1 inverted; multi-frame objects read as one volume.
//! \throw core::InputError for unreadable, inconsistent or unsupported data (naming file and tag)
core::DenseVolume read_dicom_series(const DicomScan& scan, int index, const DicomReadOptions& options);

}  // namespace formats
