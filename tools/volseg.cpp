// volseg: segmentation steps on a volume, applied in the order given on the command line (the
// thesis' island removal, threshold, sub-sampling and Gaussian steps, plus connected components and
// morphology): --label 14 --keep-largest --gaussian 2,1 ...

#include <chrono>
#include <optional>
#include <vector>

#include "formats/vdb.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/util/peak_memory.h"
#include "libcore/volume/segmentation.h"
#include "libcore/volume/step_values.h"
#include "libcore/volume/volume.h"

namespace {

core::cli::Spec spec() {
  core::cli::Spec s("volseg", "segmentation steps on a volume (.vdb), applied in the order given; each may repeat");
  s.input("input", "volume to segment (.vdb, '-' = stdin)").output("segmented volume (.vdb, '-' = stdout)");
  for (const auto& step : core::step_options()) {
    if (step.is_flag) {
      s.flag(step.name, std::string("step: ") + step.help);
    } else {
      s.list(step.name, std::string("step: ") + step.help);
    }
  }
  return s
      .option("connectivity", "6", "setting: 3-D neighbours for --keep-largest, --min-component, --fill-holes",
              core::cli::one_of({"6", "18", "26"}))
      .option("islands-connectivity", "4",
              "setting: --islands-2d neighbours, 4 (VTK's default) or 8 (VTK's SquareNeighborhood)",
              core::cli::one_of({"4", "8"}))
      .optional("island-value", "setting: --islands-2d replaces the small regions of this value only (one pass of "
                                "vtkImageIslandRemoval2D) instead of the mask's islands, then its holes")
      .optional("replace", "setting: what --islands-2d turns small regions into: with --island-value V, default 0 "
                           "(255 when V is 0); without it, what the mask's holes become (default 255)")
      .option("element", "ball", "setting: --close/--open element: ball (d^2 <= R^2) or cube ((2R+1)^3 voxels)",
              core::cli::one_of({"ball", "cube"}))
      .example("volseg frog.vdb --label 14 -o spleen.vdb")
      .example("volseg frog.vdb --label 14 --islands-2d 4 --keep-largest --gaussian 2,1 -o spleen_smooth.vdb --json")
      .example("volseg ct.vdb --threshold 300: --min-component 1000 --close 2 --fill-holes -o bone.vdb")
      .example("volseg frog.vdb --label 14 --shrink 3,3,3 -o spleen_coarse.vdb");
}

std::vector<core::SegmentationStep> steps_of(const core::cli::Args& args) {
  std::vector<core::SegmentationStep> steps;
  for (const auto& [name, value] : args.ordered_options())
    for (const auto& option : core::step_options())
      if (name == option.name) steps.push_back(core::parse_step(name, option.is_flag ? "" : value));
  if (steps.empty())
    throw core::UsageError("no step given (--label, --threshold, --islands-2d, --keep-largest, --gaussian ...; see --help)");
  return steps;
}

core::SegmentationSettings settings_of(const core::cli::Args& args) {
  core::SegmentationSettings s;
  s.connectivity = core::connectivity_3d(std::stoi(args.get<std::string>("connectivity")));
  s.is_islands_square = args.get<std::string>("islands-connectivity") == "8";
  if (args.given("island-value"))
    s.island_value = core::parse_decimal(args.get<std::string>("island-value"), "--island-value", "a number");
  if (args.given("replace")) s.replace_value = core::parse_decimal(args.get<std::string>("replace"), "--replace", "a number");
  s.element = args.get<std::string>("element") == "cube" ? core::StructuringElement::cube : core::StructuringElement::ball;
  s.threads = args.threads();
  return s;
}

std::string shape_text(const core::Volume& v) {
  const auto& g = v.geometry();
  return std::string(v.kind() == core::VolumeKind::labels ? "labels" : "image") + ", " + std::to_string(g.size[0]) +
         " x " + std::to_string(g.size[1]) + " x " + std::to_string(g.size[2]) + ", " +
         std::to_string(v.stored_voxels()) + " voxels stored";
}

void run(const core::cli::Args& args, core::cli::Report& report) {
  // Every value is checked before the input is read: a typo costs no read.
  const std::vector<core::SegmentationStep> steps = steps_of(args);
  const core::SegmentationSettings settings = settings_of(args);
  core::Volume volume = formats::read_vdb(args.input());
  const std::string input_text = shape_text(volume);

  nlohmann::json done = nlohmann::json::array();
  std::string text = "input: " + args.input() + " (" + input_text + ")\n";
  for (std::size_t n = 0; n < steps.size(); ++n) {
    const auto& step = steps[n];
    const std::string call = "--" + step.option + (step.value.empty() ? "" : " " + step.value);
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json facts;
    try {
      facts = core::apply_step(volume, step, settings);
    } catch (const core::InputError& error) {  // an empty selection: say in which file
      if (!error.where().path.empty()) throw;
      throw core::InputError(error.what(), {args.input()});
    }
    const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - start;
    facts["step"] = step.option;
    facts["value"] = step.value;
    facts["seconds"] = seconds.count();
    facts["peak_memory_bytes"] = core::peak_memory_bytes();
    text += std::to_string(n + 1) + ". " + call + ": " + core::step_summary(step, facts) + " (" +
            core::cli::format_number(seconds.count(), 3) + " s)\n";
    done.push_back(std::move(facts));
  }

  formats::VdbWriteOptions write;
  write.provenance = args.provenance();
  formats::write_vdb(volume, args.output(), write);

  const auto& g = volume.geometry();
  report.add("input", args.input());
  report.add("output", args.output());
  report.add("kind", volume.kind() == core::VolumeKind::labels ? "labels" : "image");
  report.add("dimensions", nlohmann::json{g.size[0], g.size[1], g.size[2]});
  report.add("spacing", nlohmann::json{g.spacing[0], g.spacing[1], g.spacing[2]});
  report.add("stored_voxels", volume.stored_voxels());
  report.add("steps", done);
  report.add("peak_memory_bytes", core::peak_memory_bytes());
  text += "output: " + args.output() + " (" + shape_text(volume) + ")\n";
  report.set_text(text);
}

}  // namespace

CORE_TOOL_MAIN(spec, run)
