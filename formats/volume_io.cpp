#include "formats/volume_io.h"

#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <cstring>

#include "formats/metaimage.h"
#include "formats/nifti.h"
#include "formats/nrrd.h"
#include "formats/vdb.h"
#include "libcore/volume/volume_builder.h"

namespace formats {
namespace {

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const char* tail) {
  const std::size_t n = std::strlen(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

// The table: extension -> format. ".seg.nrrd" needs no row of its own (it ends in ".nrrd").
struct Extension {
  const char* suffix;
  VolumeFormat format;
};
constexpr Extension extensions[] = {
    {".vdb", VolumeFormat::vdb},      {".nii", VolumeFormat::nifti},     {".nii.gz", VolumeFormat::nifti},
    {".hdr", VolumeFormat::nifti},    {".hdr.gz", VolumeFormat::nifti},  {".img", VolumeFormat::nifti},
    {".img.gz", VolumeFormat::nifti}, {".mhd", VolumeFormat::metaimage}, {".mha", VolumeFormat::metaimage},
    {".nrrd", VolumeFormat::nrrd},    {".nhdr", VolumeFormat::nrrd},
};

bool by_extension(const std::string& path, VolumeFormat& format) {
  const std::string lower = lowercase(path);
  for (const auto& e : extensions)
    if (ends_with(lower, e.suffix)) {
      format = e.format;
      return true;
    }
  return false;
}

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// --labels / --image for readers that decide the kind themselves (DICOM, VDB).
core::Volume apply_kind(core::Volume volume, KindRequest kind, const std::string& path) {
  if (kind == KindRequest::image) return core::converted(std::move(volume), core::VolumeKind::image, path);
  if (kind == KindRequest::labels) return core::converted(std::move(volume), core::VolumeKind::labels, path);
  return volume;
}

}  // namespace

const char* name_of(VolumeFormat format) {
  switch (format) {
    case VolumeFormat::vdb:
      return "VDB";
    case VolumeFormat::nifti:
      return "NIfTI";
    case VolumeFormat::metaimage:
      return "MetaImage";
    case VolumeFormat::nrrd:
      return "NRRD";
    case VolumeFormat::dicom:
      return "DICOM";
  }
  return "?";
}

VolumeFormat volume_format_of(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw core::InputError("no input");
  if (inputs.size() == 1 && inputs.front() == "-") return VolumeFormat::vdb;
  for (const auto& input : inputs)
    if (!exists(input)) throw core::InputError("no such file or folder", {input});
  VolumeFormat format = VolumeFormat::dicom;
  if (inputs.size() == 1 && by_extension(inputs.front(), format)) return format;
  for (const auto& input : inputs) {
    if (by_extension(input, format))
      throw core::InputError(std::string(name_of(format)) + " files are read one at a time, not with other inputs",
                             {input});
    if (!is_dicom_input(input))
      throw core::InputError(
          "unsupported input: not DICOM and no known extension (.vdb, .nii, .nii.gz, .hdr, .img, "
          ".mhd, .mha, .nrrd, .nhdr)",
          {input});
  }
  return VolumeFormat::dicom;
}

int pick_series(const DicomScan& scan, const std::string& choice) {
  if (choice.empty()) {
    if (scan.series.size() == 1) return scan.series.front().index;
    throw SeriesChoiceError(std::to_string(scan.series.size()) + " series found: pick one with --series INDEX|UID",
                            scan.series);
  }
  const bool is_index = choice.find_first_not_of("0123456789") == std::string::npos;
  for (const auto& s : scan.series)
    if (is_index ? std::to_string(s.index) == choice : s.uid == choice) return s.index;
  throw core::UsageError("--series " + choice + " matches none of the " + std::to_string(scan.series.size()) +
                         " series (see --list)");
}

VolumeInput read_volume_input(const std::vector<std::string>& inputs, const VolumeInputOptions& options) {
  VolumeInput result;
  result.format = volume_format_of(inputs);
  const std::string& path = inputs.front();
  switch (result.format) {
    case VolumeFormat::vdb: {
      core::Volume volume = read_vdb(path);
      if (volume.geometry().voxel_count() > options.read.max_voxels)
        throw core::InputError(std::to_string(volume.geometry().voxel_count()) + " voxels exceeds the limit of " +
                                   std::to_string(options.read.max_voxels) + " (--max-voxels)",
                               {path});
      result.volume = apply_kind(std::move(volume), options.read.kind, path);
      if (options.read.is_float_image) result.volume = core::as_float32(std::move(result.volume));
      break;
    }
    case VolumeFormat::nifti:
      result.volume = read_nifti_volume(path, options.read);
      break;
    case VolumeFormat::metaimage:
      result.volume = read_metaimage_volume(path, options.read);
      break;
    case VolumeFormat::nrrd:
      result.volume = read_nrrd_volume(path, options.read);
      break;
    case VolumeFormat::dicom: {
      if (options.read.frame >= 0) throw core::UsageError("--frame applies to 4-D NIfTI, MetaImage and NRRD inputs");
      const DicomScan scan = scan_dicom(inputs);
      DicomReadOptions dicom;
      dicom.is_strict = options.is_strict;
      dicom.keep_phi = options.keep_phi;
      dicom.max_voxels = options.read.max_voxels;
      dicom.is_float_image = options.read.is_float_image;
      result.volume =
          apply_kind(read_dicom_volume(scan, pick_series(scan, options.series), dicom), options.read.kind, path);
      result.skipped_files = scan.skipped_files;
      if (!result.volume.metadata().count("source_format")) result.volume.metadata()["source_format"] = "DICOM";
      break;
    }
  }
  return result;
}

}  // namespace formats
