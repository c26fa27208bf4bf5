#pragma once
//! \file Reading volumes by file name: the one table that maps inputs to volume formats.
//!
//! By extension (case-insensitive): `.vdb`; `.nii`, `.nii.gz`, `.hdr`, `.hdr.gz`, `.img`, `.img.gz`
//! (NIfTI); `.mhd`, `.mha` (MetaImage); `.nrrd`, `.nhdr`, `.seg.nrrd` (NRRD). Otherwise DICOM: a
//! folder, a DICOMDIR, or files with the DICM preamble (several files or folders together). "-" is a
//! `.vdb` on stdin.

#include <cstddef>
#include <string>
#include <vector>

#include "formats/dicom.h"
#include "formats/volume_options.h"
#include "libcore/errors.h"
#include "libcore/volume/volume.h"

namespace formats {

enum class VolumeFormat { vdb, nifti, metaimage, nrrd, dicom };
//! "VDB", "NIfTI", "MetaImage", "NRRD", "DICOM".
const char* name_of(VolumeFormat format);

//! \throw core::InputError for a missing input, an unknown extension on a file that is not DICOM,
//! or several inputs that are not all DICOM
VolumeFormat volume_format_of(const std::vector<std::string>& inputs);

struct VolumeInputOptions {
  VolumeReadOptions read;             //!< kind, max_voxels, frame (frame: NIfTI/MetaImage/NRRD)
  std::string series;                 //!< DICOM: 1-based index or SeriesInstanceUID; "" = the only one
  bool is_strict = false;             //!< DICOM: uneven or missing slices are errors
  std::vector<std::string> keep_phi;  //!< DICOM: attribute keywords to keep (--keep-phi)
};

struct VolumeInput {
  VolumeFormat format = VolumeFormat::vdb;
  core::Volume volume;            //!< sparse: never a dense copy of the input
  std::size_t skipped_files = 0;  //!< DICOM: files that were not DICOM images
};

//! Thrown when DICOM inputs hold several series and none was picked; carries the series to list.
struct SeriesChoiceError : core::InputError {
  SeriesChoiceError(const std::string& what, std::vector<DicomSeriesInfo> found)
      : core::InputError(what), series(std::move(found)) {}
  std::vector<DicomSeriesInfo> series;
};

//! Reads `inputs` (one file of a single-file format, or DICOM files and folders) into a sparse volume,
//! with "source_format" in its metadata. Memory: the volume and a few slices of the input (plus, with a
//! forced kind that differs from the input's, for DICOM and .vdb, a second copy while converting).
//! \throw SeriesChoiceError, core::InputError (bad input), core::UsageError (--series that matches
//! nothing, --frame on DICOM)
VolumeInput read_volume_input(const std::vector<std::string>& inputs, const VolumeInputOptions& options);

//! The series of `scan` picked by `choice` (1-based index or UID) as an index for read_dicom_series.
//! \throw SeriesChoiceError when `choice` is empty and there are several; core::UsageError when it
//! matches none
int pick_series(const DicomScan& scan, const std::string& choice);

}  // namespace formats
