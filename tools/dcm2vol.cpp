// dcm2vol: a scan or a segmentation in its native format (DICOM, NIfTI, MetaImage, NRRD) into a
// sparse .vdb volume (the thesis' "read slices" step, with the VOI as --crop).

#include <iostream>

#include "formats/dicom_list.h"
#include "formats/vdb.h"
#include "formats/volume_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/volume/crop.h"
#include "libcore/volume/held_bytes.h"
#include "libcore/volume/volume.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("dcm2vol", "read a scan or a segmentation into a .vdb volume")
      .inputs(
          "inputs",
          "DICOM folder(s), files or DICOMDIR; or one .nii/.nii.gz/.hdr/.img, .mhd/.mha, .nrrd/.nhdr/.seg.nrrd, .vdb")
      .optional_output("volume to write (.vdb, '-' = stdout); required unless --list")
      .flag("list", "list the DICOM series found (index, UID, modality, description, slices, size, spacing) and exit")
      .optional("series", "DICOM series to read: its index in --list or its SeriesInstanceUID")
      .flag("labels", "store integer labels (int32) whatever the data looks like")
      .flag("image", "store an image whatever the data looks like")
      .flag("float",
            "store an image as float32 (FloatGrid, which every OpenVDB program reads); by default 8- and 16-bit "
            "integer scans keep an integer grid of their own width (uint8, int16, uint16)")
      .optional("crop", "keep voxels i0:i1,j0:j1,k0:k1 (inclusive indices, as VTK's VOI; an empty end = first/last)")
      .optional("frame", "4-D NIfTI/MetaImage/NRRD: the frame to read (0-based)")
      .flag("strict", "DICOM: uneven spacing, missing or duplicated slices are errors, not warnings")
      .list("keep-phi", "DICOM: keep this patient-identifying attribute (keyword, repeatable)")
      .option("max-voxels", "2147483648", "refuse inputs with more voxels (checked before allocating)")
      .example("dcm2vol scans/ct_head/ -o head.vdb")
      .example("dcm2vol scans/ --list")
      .example("dcm2vol scans/ --series 2 -o t1.vdb")
      .example("dcm2vol frogtissue.mhd --crop 100:299,50:249,0:135 -o frog_voi.vdb")
      .example("dcm2vol brain.seg.nrrd -o brain_labels.vdb --json");
}

std::size_t parse_max_voxels(const std::string& text) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoull(text) == 0)
    throw core::UsageError("--max-voxels wants a positive whole number, got '" + text + "'");
  return static_cast<std::size_t>(std::stoull(text));
}

int parse_frame(const std::string& text) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    throw core::UsageError("--frame wants a frame number (0-based), got '" + text + "'");
  return std::stoi(text);
}

nlohmann::json triple(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void list_series(const core::cli::Args& args, core::cli::Report& report) {
  if (formats::volume_format_of(args.inputs()) != formats::VolumeFormat::dicom)
    throw core::UsageError("--list applies to DICOM inputs");
  const formats::DicomScan scan = formats::scan_dicom(args.inputs());
  report.json() = formats::series_json(scan.series);
  report.add("skipped_files", scan.skipped_files);
  report.set_data(formats::series_table(scan.series));
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  if (args.flag("labels") && args.flag("image")) throw core::UsageError("--labels and --image exclude each other");
  if (args.flag("list")) {
    if (args.has_output()) throw core::UsageError("--list writes no volume; drop -o");
    list_series(args, report);
    return;
  }
  if (!args.has_output()) throw core::UsageError("-o OUT.vdb is required (or --list)");

  formats::VolumeInputOptions options;
  options.read.kind = args.flag("labels")  ? formats::KindRequest::labels
                      : args.flag("image") ? formats::KindRequest::image
                                           : formats::KindRequest::automatic;
  options.read.is_float_image = args.flag("float");
  options.read.max_voxels = parse_max_voxels(args.get<std::string>("max-voxels"));
  if (args.given("frame")) options.read.frame = parse_frame(args.get<std::string>("frame"));
  if (args.given("series")) options.series = args.get<std::string>("series");
  options.is_strict = args.flag("strict");
  options.keep_phi = args.list("keep-phi");
  // Check --crop before reading: a typo should not cost a long read.
  const bool has_crop = args.given("crop");
  const core::CropBox box = has_crop ? core::parse_crop_box(args.get<std::string>("crop")) : core::CropBox{};

  formats::VolumeInput input;
  try {
    input = formats::read_volume_input(args.inputs(), options);
  } catch (const formats::SeriesChoiceError& error) {
    // The contract: print the list on stdout, then fail with one error line.
    if (args.json()) {
      std::cout << formats::series_json(error.series).dump() << "\n";
    } else {
      std::cout << formats::series_table(error.series);
    }
    std::cout.flush();
    throw;
  }
  // Read sparse, slab by slab: the memory of the volume itself, never a dense copy.
  core::Volume volume = has_crop ? core::crop(input.volume, box) : std::move(input.volume);
  input.volume = core::Volume{};
  formats::VdbWriteOptions write;
  write.provenance = args.provenance();
  formats::write_vdb(volume, args.output(), write);

  const core::GridGeometry& g = volume.geometry();
  report.add("input",
             args.inputs().size() == 1 ? args.inputs().front() : std::to_string(args.inputs().size()) + " inputs");
  report.add("input_format", formats::name_of(input.format));
  report.add("output", args.output());
  report.add("kind", volume.kind() == core::VolumeKind::labels ? "labels" : "image");
  report.add("value_type", core::name_of(volume.value_type()));
  report.add("dimensions", nlohmann::json{g.size[0], g.size[1], g.size[2]});
  report.add("spacing", triple(g.spacing));
  report.add("origin", triple(g.origin));
  report.add("voxels", g.voxel_count());
  report.add("stored_voxels", volume.stored_voxels());
  report.add("dense_bytes", volume.dense_bytes());
  report.add("stored_bytes", core::held_bytes(volume));  // what the volume holds (its block store), not a grid's figure
  if (input.format == formats::VolumeFormat::dicom) report.add("skipped_files", input.skipped_files);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
