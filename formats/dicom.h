#pragma once
//! \file DICOM series (through GDCM): finding series in folders, files or a DICOMDIR, and reading one
//! into a sparse Volume with the patient-coordinate geometry. Patient-identifying attributes never
//! leave this module unless the caller lists them in DicomReadOptions::keep_phi: metadata is a
//! whitelist, and errors and warnings name files and tags, never values (GDCM's own trace output,
//! which may quote values, is switched off).
//!
//! Every transfer syntax GDCM decodes is read (uncompressed little/big endian, implicit VR, deflate,
//! RLE, JPEG baseline/extended/lossless, JPEG-LS, JPEG 2000). Greyscale only (MONOCHROME1/2, one
//! sample per pixel), 1/8/16/32 bits allocated, any BitsStored/HighBit.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "libcore/volume/dense_volume.h"
#include "libcore/volume/volume.h"

namespace formats {

//! What --list shows of one series: nothing that identifies the patient.
struct DicomSeriesInfo {
  int index = 0;            //!< 1-based position in the scan, stable for the same inputs (series sorted by UID)
  std::string uid;          //!< SeriesInstanceUID
  std::string modality;     //!< CT, MR, SEG...
  std::string description;  //!< SeriesDescription
  std::size_t slices = 0;   //!< files, or frames of a multi-frame object
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{0, 0, 0};  //!< mm; slice spacing from positions
};

namespace detail {
struct DicomHeaders;  // dicom.cpp
}  // namespace detail

struct DicomScan {
  std::vector<DicomSeriesInfo> series;
  std::vector<std::vector<std::string>> files;  //!< per series, the files that hold it
  std::size_t skipped_files = 0;                //!< files that are not DICOM (or hold no image)
  //! What the scan read of each file's header (checked structure, geometry, pixel layout; nothing
  //! that identifies the patient), so that reading a series decodes only its pixels. A file whose
  //! size or modification time has changed since is read again; null: every file is.
  std::shared_ptr<const detail::DicomHeaders> headers;
};

//! True for a folder, a DICOMDIR, or a file with the "DICM" preamble (or an old ACR-NEMA-style
//! DICOM file GDCM can read).
bool is_dicom_input(const std::string& path);

//! Groups every image of `inputs` (folders searched recursively, files, DICOMDIRs: a file whose name
//! contains "DICOMDIR", read for the files it refers to) by SeriesInstanceUID; series sorted by UID.
//! Files that are not DICOM or hold no image are counted in skipped_files; a second copy of a
//! SOPInstanceUID is ignored. Reads headers only (GDCM stops before the pixel data).
//! \throw core::InputError when an input is missing or no DICOM image is found (naming the input)
DicomScan scan_dicom(const std::vector<std::string>& inputs);

struct DicomReadOptions {
  bool is_strict = false;             //!< uneven spacing, missing or duplicated slices are errors
  std::vector<std::string> keep_phi;  //!< attribute keywords the user asked to keep (--keep-phi), e.g. "PatientID"
  std::size_t max_voxels = std::size_t(1) << 31;  //!< refuse larger volumes before allocating
  //! Images as float32. Otherwise integer pixels with a whole rescaling (most CT and MR) keep an
  //! integer type (core::ValueType) of the stored values' width after rescaling.
  bool is_float_image = false;
};

//! Reads series `index` (1-based, as DicomSeriesInfo::index) of `scan` (the headers it holds, its
//! files' pixels) into an `image` volume
//! (float scanner values: RescaleSlope/Intercept of each slice or frame applied; MONOCHROME1 stored
//! values inverted over the stored range first, so that brighter is higher), or, for Modality SEG,
//! a `labels` volume (BINARY/FRACTIONAL frames mark their ReferencedSegmentNumber, LABELMAP values
//! are labels; metadata "segment.<n>" = SegmentLabel).
//!
//! Slices (files, or frames of multi-frame objects: enhanced CT/MR functional groups, RT dose
//! GridFrameOffsetVector) are sorted by ImagePositionPatient projected on the slice normal
//! (row cosine x column cosine). Geometry: direction columns = row cosine, column cosine,
//! unit(last position - first position) (sheared for a tilted gantry); spacing = (PixelSpacing[1],
//! PixelSpacing[0], distance first-last / steps); origin = first position. Irregular sampling is a
//! warning (an InputError with is_strict), naming the gap in mm: a gap of about k x spacing leaves
//! k - 1 slices filled with the series' lowest value (labels: 0), so every acquired slice keeps its
//! position; of slices at a repeated position the first (lowest InstanceNumber) is kept; uneven
//! gaps are spread evenly between the first and last slice.
//!
//! Metadata: source and source_format = "dicom", modality, series_description, series_uid,
//! manufacturer_model, slices (positions read), dicom.transfer_syntax, dicom.missing_slices, and
//! "dicom.<Keyword>" for each keyword of options.keep_phi present in the first file.
//! Memory: the sparse volume, one slab of 8 slices (as floats or labels) and one decoded file: the
//! slices are read in k order and go into the volume a slab at a time.
//! \throw core::InputError for unreadable, inconsistent or unsupported data (naming file and tag):
//! truncated pixel data, different Rows/Columns/orientation/PixelSpacing between slices, colour
//! images, a volume over max_voxels (checked before allocating)
//! \throw core::UsageError for a keep_phi keyword the DICOM dictionary does not know
core::Volume read_dicom_volume(const DicomScan& scan, int index, const DicomReadOptions& options);
//! The same as a dense volume (every voxel), for callers that want one.
core::DenseVolume read_dicom_series(const DicomScan& scan, int index, const DicomReadOptions& options);

}  // namespace formats
