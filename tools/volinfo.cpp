// volinfo: what a volume holds: dimensions, spacing, transform, value range, stored voxels and
// memory, and for label maps the voxel count per label.

#include <cstdio>

#include "formats/vdb.h"
#include "formats/volume_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/volume/volume.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("volinfo", "dimensions, spacing, transform, value range and voxels per label of a volume")
      .inputs("inputs", "a .vdb ('-' = stdin) or anything dcm2vol reads (DICOM, NIfTI, MetaImage, NRRD)")
      .optional("series", "DICOM series to describe: its index in dcm2vol --list or its UID")
      .optional("frame", "4-D NIfTI/MetaImage/NRRD: the frame to describe (0-based)")
      .flag("labels", "read a non-VDB input as labels")
      .flag("image", "read a non-VDB input as an image")
      .option("max-voxels", "2147483648", "refuse inputs with more voxels (checked before allocating)")
      .example("volinfo frog.vdb")
      .example("volinfo frogtissue.mhd --json");
}

std::string number(double value) { return core::cli::format_number(value, 10); }

std::string vector_text(const std::array<double, 3>& v) {
  return number(v[0]) + " " + number(v[1]) + " " + number(v[2]);
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  if (args.flag("labels") && args.flag("image")) throw core::UsageError("--labels and --image exclude each other");
  const std::string max_text = args.get<std::string>("max-voxels");
  if (max_text.empty() || max_text.size() > 19 || max_text.find_first_not_of("0123456789") != std::string::npos)
    throw core::UsageError("--max-voxels wants a positive whole number, got '" + max_text + "'");

  const formats::VolumeFormat format = formats::volume_format_of(args.inputs());
  core::Volume volume;
  if (format == formats::VolumeFormat::vdb) {
    if (args.flag("labels") || args.flag("image") || args.given("frame") || args.given("series"))
      throw core::UsageError("--labels, --image, --frame and --series apply to non-VDB inputs");
    volume = formats::read_vdb(args.inputs().front());
  } else {
    formats::VolumeInputOptions options;
    options.read.kind = args.flag("labels")  ? formats::KindRequest::labels
                        : args.flag("image") ? formats::KindRequest::image
                                             : formats::KindRequest::automatic;
    options.read.max_voxels = static_cast<std::size_t>(std::stoull(max_text));
    if (args.given("frame")) {
      const std::string frame = args.get<std::string>("frame");
      if (frame.empty() || frame.size() > 9 || frame.find_first_not_of("0123456789") != std::string::npos)
        throw core::UsageError("--frame wants a frame number (0-based), got '" + frame + "'");
      options.read.frame = std::stoi(frame);
    }
    if (args.given("series")) options.series = args.get<std::string>("series");
    volume = formats::read_volume_input(args.inputs(), options).volume;
  }

  const core::GridGeometry& g = volume.geometry();
  const core::ValueRange range = volume.value_range();
  const bool is_labels = volume.kind() == core::VolumeKind::labels;
  report.add("input",
             args.inputs().size() == 1 ? args.inputs().front() : std::to_string(args.inputs().size()) + " inputs");
  report.add("format", formats::name_of(format));
  report.add("kind", is_labels ? "labels" : "image");
  report.add("value_type", core::name_of(volume.value_type()));
  report.add("dimensions", nlohmann::json{g.size[0], g.size[1], g.size[2]});
  report.add("spacing", g.spacing);
  report.add("origin", g.origin);
  report.add("direction", g.direction);
  report.add("voxels", g.voxel_count());
  report.add("value_range", nlohmann::json{{"min", range.min}, {"max", range.max}});
  report.add("stored_voxels", volume.stored_voxels());
  report.add("memory_bytes", volume.memory_bytes());
  report.add("dense_bytes", volume.dense_bytes());
  nlohmann::json labels = nlohmann::json::object();
  std::string label_lines;
  if (is_labels) {
    for (const auto& [label, count] : volume.label_counts()) {
      labels[std::to_string(label)] = count;
      label_lines += "  " + std::to_string(label) + ": " + std::to_string(count);
      const auto name = volume.metadata().find("segment." + std::to_string(label));
      if (name != volume.metadata().end()) label_lines += " (" + name->second + ")";
      label_lines += "\n";
    }
    report.add("labels", labels);
  }
  report.add("metadata", volume.metadata());

  std::string text;
  text += "input: " + report.json()["input"].get<std::string>() + " (" + formats::name_of(format) + ")\n";
  text += std::string("kind: ") + (is_labels ? "labels" : "image") + " (" + core::name_of(volume.value_type()) + ")\n";
  text += "dimensions: " + std::to_string(g.size[0]) + " x " + std::to_string(g.size[1]) + " x " +
          std::to_string(g.size[2]) + " (" + std::to_string(g.voxel_count()) + " voxels)\n";
  text += "spacing (mm): " + vector_text(g.spacing) + "\n";
  text += "origin (mm): " + vector_text(g.origin) + "\n";
  text += "direction (columns = axes i, j, k):\n";
  for (std::size_t r = 0; r < 3; ++r)
    text += "  " + number(g.direction[r * 3]) + " " + number(g.direction[r * 3 + 1]) + " " +
            number(g.direction[r * 3 + 2]) + "\n";
  text += "value range: " + number(range.min) + " .. " + number(range.max) + "\n";
  char memory[160];
  std::snprintf(
      memory, sizeof memory, "stored voxels: %zu (%.2f%%), memory %.2f MB, dense %.2f MB\n", volume.stored_voxels(),
      g.voxel_count() ? 100.0 * static_cast<double>(volume.stored_voxels()) / static_cast<double>(g.voxel_count())
                      : 0.0,
      static_cast<double>(volume.memory_bytes()) / 1e6, static_cast<double>(volume.dense_bytes()) / 1e6);
  text += memory;
  if (is_labels) text += "voxels per label:\n" + label_lines;
  for (const auto& [key, value] : volume.metadata()) text += "metadata " + key + ": " + value + "\n";
  report.set_text(text);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
