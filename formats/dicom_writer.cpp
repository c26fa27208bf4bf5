#include "formats/dicom_writer.h"

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmTransferSyntax.h>
#include <gdcmWriter.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

#include "libcore/errors.h"
#include "libcore/version.h"

namespace formats {

namespace {

namespace fs = std::filesystem;

// MR Image Storage.
const char* const kMrImageStorage = "1.2.840.10008.5.1.4.1.1.4";

void put_text(gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element, gdcm::VR vr, std::string value) {
  if (value.size() % 2 == 1) value += vr == gdcm::VR::UI ? '\0' : ' ';
  gdcm::DataElement de(gdcm::Tag(group, element));
  de.SetVR(vr);
  de.SetByteValue(value.data(), static_cast<std::uint32_t>(value.size()));
  ds.Replace(de);
}

void put_us(gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element, unsigned value) {
  const std::uint16_t v = static_cast<std::uint16_t>(value);
  gdcm::DataElement de(gdcm::Tag(group, element));
  de.SetVR(gdcm::VR::US);
  de.SetByteValue(reinterpret_cast<const char*>(&v), 2);
  ds.Replace(de);
}

// DS values hold at most 16 characters: 10 significant digits fit any sign and exponent.
std::string decimal_string(const std::vector<double>& values) {
  std::string out;
  for (double v : values) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", std::abs(v) < 1e-12 ? 0.0 : v);
    if (!out.empty()) out += '\\';
    out += buffer;
  }
  return out;
}

// FNV-1a over bytes: UIDs that follow the content, so rewriting the same volume gives the same files.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ULL;
  return hash;
}

struct Stored {
  std::vector<std::uint16_t> values;
  double slope = 1, intercept = 0;
};

// Whole numbers in 0..65535 are kept exactly; anything else is mapped onto the full 16-bit range.
Stored to_stored(const std::vector<float>& image) {
  Stored stored;
  stored.values.resize(image.size());
  if (image.empty()) return stored;
  const auto [lo, hi] = std::minmax_element(image.begin(), image.end());
  const bool is_exact = *lo >= 0 && *hi <= 65535 &&
                        std::all_of(image.begin(), image.end(), [](float v) { return v == std::floor(v); });
  if (!is_exact) {
    stored.intercept = *lo;
    stored.slope = *hi > *lo ? (static_cast<double>(*hi) - *lo) / 65535.0 : 1.0;
    // The DS text is what readers see: map with the slope and intercept as written.
    stored.slope = std::stod(decimal_string({stored.slope}));
    stored.intercept = std::stod(decimal_string({stored.intercept}));
  }
  for (std::size_t v = 0; v < image.size(); ++v) {
    const double s = std::round((image[v] - stored.intercept) / stored.slope);
    stored.values[v] = static_cast<std::uint16_t>(std::clamp(s, 0.0, 65535.0));
  }
  return stored;
}

// Swaps a finished temporary folder into place; the previous folder of that name goes only after.
void replace_folder(const fs::path& temp, const fs::path& target) {
  std::error_code ec;
  fs::path old;
  if (fs::exists(target, ec)) {
    old = target;
    old += ".old-" + temp.filename().string();
    fs::rename(target, old, ec);
    if (ec) throw core::OutputError("cannot move the previous folder aside: " + ec.message(), {target.string()});
  }
  fs::rename(temp, target, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target, ec);
    throw core::OutputError("cannot rename the finished series into place: " + ec.message(), {target.string()});
  }
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace

void write_dicom_series(const core::DenseVolume& volume, const std::string& folder, const DicomWriteOptions& options) {
  if (volume.kind != core::VolumeKind::image) throw core::UsageError("a DICOM series is written from an image volume", {folder});
  const core::GridGeometry& g = volume.geometry;
  if (g.voxel_count() == 0 || volume.image.size() != g.voxel_count())
    throw core::UsageError("the volume to write as DICOM is empty", {folder});
  if (g.size[0] > 65535 || g.size[1] > 65535) throw core::UsageError("slices over 65535 pixels across do not fit DICOM", {folder});

  const Stored stored = to_stored(volume.image);
  std::uint64_t hash = fnv1a(stored.values.data(), stored.values.size() * sizeof(std::uint16_t));
  hash = fnv1a(&g.size, sizeof g.size, hash);
  hash = fnv1a(g.spacing.data(), sizeof g.spacing, hash);
  hash = fnv1a(g.origin.data(), sizeof g.origin, hash);
  hash = fnv1a(g.direction.data(), sizeof g.direction, hash);
  const std::string root = "2.25." + std::to_string(hash);

  std::string description = options.series_description;
  if (description.empty()) {
    const auto it = volume.metadata.find("series_description");
    if (it != volume.metadata.end()) description = it->second;
  }

  const fs::path target = fs::path(folder).lexically_normal();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = (parent / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw core::OutputError("cannot create a temporary folder beside the output", {folder});
  const fs::path temp = pattern;

  try {
    const std::size_t slice_voxels = static_cast<std::size_t>(g.size[0]) * static_cast<std::size_t>(g.size[1]);
    const std::vector<double> orientation{g.direction[0], g.direction[3], g.direction[6],
                                          g.direction[1], g.direction[4], g.direction[7]};
    for (int k = 0; k < g.size[2]; ++k) {
      gdcm::DataSet ds;
      const std::string sop = root + ".3." + std::to_string(k + 1);
      put_text(ds, 0x0008, 0x0008, gdcm::VR::CS, "DERIVED\\SECONDARY");
      put_text(ds, 0x0008, 0x0016, gdcm::VR::UI, kMrImageStorage);
      put_text(ds, 0x0008, 0x0018, gdcm::VR::UI, sop);
      put_text(ds, 0x0008, 0x0060, gdcm::VR::CS, "MR");
      put_text(ds, 0x0008, 0x0070, gdcm::VR::LO, "medmesh");
      put_text(ds, 0x0008, 0x103e, gdcm::VR::LO, description);
      put_text(ds, 0x0008, 0x1090, gdcm::VR::LO, "medmesh phantom");
      if (!options.provenance.empty()) put_text(ds, 0x0008, 0x2111, gdcm::VR::ST, options.provenance);
      put_text(ds, 0x0010, 0x0010, gdcm::VR::PN, options.patient_name);
      put_text(ds, 0x0010, 0x0020, gdcm::VR::LO, options.patient_name);
      put_text(ds, 0x0018, 0x0050, gdcm::VR::DS, decimal_string({g.spacing[2]}));
      put_text(ds, 0x0018, 0x0088, gdcm::VR::DS, decimal_string({g.spacing[2]}));
      put_text(ds, 0x0018, 0x1020, gdcm::VR::LO, std::string("medmesh ") + core::version);
      put_text(ds, 0x0020, 0x000d, gdcm::VR::UI, root + ".1");
      put_text(ds, 0x0020, 0x000e, gdcm::VR::UI, root + ".2");
      put_text(ds, 0x0020, 0x0011, gdcm::VR::IS, "1");
      put_text(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(k + 1));
      const core::Vec3 p = g.to_world(0, 0, k);
      put_text(ds, 0x0020, 0x0032, gdcm::VR::DS, decimal_string({p[0], p[1], p[2]}));
      put_text(ds, 0x0020, 0x0037, gdcm::VR::DS, decimal_string(orientation));
      put_text(ds, 0x0020, 0x0052, gdcm::VR::UI, root + ".4");
      put_us(ds, 0x0028, 0x0002, 1);
      put_text(ds, 0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2");
      put_us(ds, 0x0028, 0x0010, static_cast<unsigned>(g.size[1]));
      put_us(ds, 0x0028, 0x0011, static_cast<unsigned>(g.size[0]));
      put_text(ds, 0x0028, 0x0030, gdcm::VR::DS, decimal_string({g.spacing[1], g.spacing[0]}));
      put_us(ds, 0x0028, 0x0100, 16);
      put_us(ds, 0x0028, 0x0101, 16);
      put_us(ds, 0x0028, 0x0102, 15);
      put_us(ds, 0x0028, 0x0103, 0);
      put_text(ds, 0x0028, 0x1052, gdcm::VR::DS, decimal_string({stored.intercept}));
      put_text(ds, 0x0028, 0x1053, gdcm::VR::DS, decimal_string({stored.slope}));
      // Pixel data: little-endian words, i fastest (columns), then j (rows).
      std::string bytes(slice_voxels * 2, '\0');
      const std::uint16_t* slice = stored.values.data() + static_cast<std::size_t>(k) * slice_voxels;
      for (std::size_t v = 0; v < slice_voxels; ++v) {
        bytes[2 * v] = static_cast<char>(slice[v] & 0xff);
        bytes[2 * v + 1] = static_cast<char>(slice[v] >> 8);
      }
      gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
      pixels.SetVR(gdcm::VR::OW);
      pixels.SetByteValue(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
      ds.Replace(pixels);

      char name[32];
      std::snprintf(name, sizeof name, "IM%04d.dcm", k + 1);
      const fs::path file = temp / name;
      gdcm::Writer writer;
      writer.SetFileName(file.string().c_str());
      writer.GetFile().SetDataSet(ds);
      writer.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
      if (!writer.Write()) throw core::OutputError("cannot write slice " + std::to_string(k + 1), {(target / name).string()});
    }
    replace_folder(temp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(temp, ec);
    throw;
  }
}

}  // namespace formats
