#pragma once
//! \file volseg's steps: each command-line step (--label 14, --gaussian 2,1 ...) parsed into a
//! SegmentationStep and applied to a volume, with the facts the tool reports (voxels selected,
//! removed, components...). Steps run in the order given and may repeat; the settings
//! (--connectivity, --island-value, --replace, --islands-connectivity, --element, --threads) apply to
//! every step wherever they stand on the command line.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "libcore/volume/morphology.h"
#include "libcore/volume/neighbourhood.h"
#include "libcore/volume/select.h"
#include "libcore/volume/volume.h"

namespace core {

enum class StepKind { label, threshold, islands_2d, keep_largest, min_component, close, open, fill_holes, gaussian,
                      shrink, resample };

//! One step option of volseg, for its --help and its parser.
struct StepOption {
  StepKind kind;
  const char* name;  //!< option name without dashes
  bool is_flag;      //!< takes no value
  const char* help;
};
//! Every step option, in the order --help lists them.
const std::vector<StepOption>& step_options();
//! The step an option name stands for, or nothing when it is a setting.
std::optional<StepKind> step_kind_of(const std::string& option);

struct SegmentationStep {
  StepKind kind = StepKind::label;
  std::string option;  //!< as given, without dashes
  std::string value;   //!< as given ("" for flags)
  std::vector<std::int32_t> labels;  //!< label
  ValueInterval range;               //!< threshold
  int count = 0;                     //!< islands-2d: area; min-component: voxels; close/open: radius
  double sigma = 0, radius_factor = 1.5;  //!< gaussian
  std::array<int, 3> factors{1, 1, 1};    //!< shrink
  double spacing = 0;                     //!< resample, mm
};

//! \brief Parses one step from its option name (without dashes) and value.
//! \throw UsageError naming the option when the value is malformed or out of range
SegmentationStep parse_step(const std::string& option, const std::string& value);

struct SegmentationSettings {
  Connectivity3D connectivity = Connectivity3D::faces;  //!< components and fill-holes
  bool is_islands_square = false;                       //!< islands-2d: 8-connectivity
  std::optional<double> island_value;                   //!< islands-2d: one pass on this value
  std::optional<double> replace_value;                  //!< islands-2d: what small regions become
  StructuringElement element = StructuringElement::ball;  //!< close/open
  int threads = 1;
};

//! \brief Applies `step` to `volume` in place and returns what it did: always "voxels_in" and
//!   "voxels_out" (stored voxels before and after), plus the step's own counts, e.g. "selected"
//!   (label, threshold), "components"/"removed_components"/"removed_voxels" (keep-largest,
//!   min-component), "added"/"removed" (close, open, fill-holes), "radius" (gaussian).
//! \throw UsageError when the step does not apply to the volume (a blur of labels...), InputError for
//!   an empty selection
nlohmann::json apply_step(Volume& volume, const SegmentationStep& step, const SegmentationSettings& settings);

//! One line saying what a step did, from apply_step's facts ("3891 voxels selected").
std::string step_summary(const SegmentationStep& step, const nlohmann::json& facts);

}  // namespace core
