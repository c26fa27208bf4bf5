// volphantom: a synthetic multi-organ phantom with MR-like intensities and noise, written as a DICOM
// series, so the pipeline (dcm2vol, thresholding, connected components, meshing) can run on a scan
// without patient data; optionally with its true labels as a .vdb to judge a segmentation by.

#include <cstdlib>
#include <string>
#include <vector>

#include "formats/dicom_writer.h"
#include "formats/vdb.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/volume/phantom.h"
#include "libcore/volume/volume.h"

namespace {

core::cli::Spec spec() {
  return core::cli::Spec("volphantom", "a synthetic multi-organ MR-like phantom as a DICOM series")
      .output("folder for the DICOM series (IM0001.dcm, ...; replaced whole)")
      .option("size", "96,96,48", "voxels along i,j,k (each >= 8)")
      .option("spacing", "1.5", "voxel size in mm: one value, or i,j,k")
      .option("noise", 30.0, "standard deviation of the Gaussian noise (intensities: air 20, body 300, liver 600, "
                             "spleen 900, kidney 1200)",
              core::cli::at_least(0.0))
      .option("seed", 1, "noise seed: the same seed gives the same series", core::cli::at_least(0))
      .optional("truth", "also write the true labels (1 body, 2 liver, 3 spleen and lesion, 4 kidneys) to this .vdb")
      .example("volphantom -o phantom_dicom")
      .example("volphantom --size 64,64,32 --spacing 2 --noise 50 --seed 7 -o small --truth small_truth.vdb --json");
}

std::vector<double> parse_numbers(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, comma - start);
    char* end = nullptr;
    const double value = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0') throw core::UsageError("--" + option + " wants numbers separated by commas, got '" + text + "'");
    values.push_back(value);
    start = comma + 1;
  }
  return values;
}

core::PhantomParams params_of(const core::cli::Args& args) {
  core::PhantomParams params;
  const std::vector<double> size = parse_numbers("size", args.get<std::string>("size"));
  if (size.size() != 3) throw core::UsageError("--size wants three whole numbers i,j,k");
  for (int a = 0; a < 3; ++a) {
    if (size[a] != static_cast<int>(size[a]) || size[a] < 8 || size[a] > 4096)
      throw core::UsageError("--size wants whole numbers from 8 to 4096, got '" + args.get<std::string>("size") + "'");
    params.size[a] = static_cast<int>(size[a]);
  }
  std::vector<double> spacing = parse_numbers("spacing", args.get<std::string>("spacing"));
  if (spacing.size() == 1) spacing.assign(3, spacing[0]);
  if (spacing.size() != 3) throw core::UsageError("--spacing wants one value or three (i,j,k)");
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0) || spacing[a] > 1000) throw core::UsageError("--spacing wants sizes above 0 mm, got '" + args.get<std::string>("spacing") + "'");
    params.spacing[a] = spacing[a];
  }
  params.noise = args.get<double>("noise");
  params.seed = static_cast<std::uint64_t>(args.get<int>("seed"));
  return params;
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  const core::PhantomParams params = params_of(args);
  const core::DenseVolume labels = core::phantom_labels(params);
  const core::DenseVolume image = core::phantom_image(labels, params);

  formats::DicomWriteOptions options;
  options.provenance = args.provenance();
  formats::write_dicom_series(image, args.output(), options);
  if (args.given("truth"))
    formats::write_vdb(core::Volume::from_dense(labels), args.get<std::string>("truth"), {args.provenance()});

  std::vector<std::size_t> counts(core::phantom_organs().size() + 1, 0);
  for (const std::int32_t label : labels.labels) ++counts[static_cast<std::size_t>(label)];
  nlohmann::json organs = nlohmann::json::array();
  std::string text = args.output() + ": " + std::to_string(params.size[2]) + " slices of " + std::to_string(params.size[0]) +
                     " x " + std::to_string(params.size[1]) + ", spacing " + core::cli::format_number(params.spacing[0]) + " " +
                     core::cli::format_number(params.spacing[1]) + " " + core::cli::format_number(params.spacing[2]) +
                     " mm, noise " + core::cli::format_number(params.noise) + ", seed " + std::to_string(params.seed) + "\n";
  text += "label  organ   intensity  voxels\n";
  for (const core::PhantomOrgan& organ : core::phantom_organs()) {
    const std::size_t n = counts[static_cast<std::size_t>(organ.label)];
    organs.push_back({{"label", organ.label}, {"name", organ.name}, {"intensity", organ.intensity}, {"voxels", n}});
    char line[96];
    std::snprintf(line, sizeof line, "%5d  %-7s %9.0f  %zu\n", organ.label, organ.name, static_cast<double>(organ.intensity), n);
    text += line;
  }
  report.add("output", args.output());
  report.add("size", nlohmann::json{params.size[0], params.size[1], params.size[2]});
  report.add("spacing", nlohmann::json{params.spacing[0], params.spacing[1], params.spacing[2]});
  report.add("origin", nlohmann::json{labels.geometry.origin[0], labels.geometry.origin[1], labels.geometry.origin[2]});
  report.add("noise", params.noise);
  report.add("seed", params.seed);
  report.add("files", params.size[2]);
  report.add("background_intensity", core::kPhantomBackground);
  report.add("organs", organs);
  if (args.given("truth")) report.add("truth", args.get<std::string>("truth"));
  report.set_text(text);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
