#include "libcore/volume/segmentation.h"

#include <cmath>

#include "libcore/cli/report.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"
#include "libcore/volume/components.h"
#include "libcore/volume/fill_holes.h"
#include "libcore/volume/gaussian.h"
#include "libcore/volume/islands_2d.h"
#include "libcore/volume/resample.h"
#include "libcore/volume/shrink.h"
#include "libcore/volume/step_values.h"

namespace core {

namespace {

int positive_whole(const std::string& text, const std::string& option, const std::string& what) {
  const int n = parse_whole(text, option, what);
  if (n < 1) throw UsageError(option + " wants " + what + ", got '" + text + "'");
  return n;
}

double positive_decimal(const std::string& text, const std::string& option, const std::string& what) {
  const double v = parse_decimal(text, option, what);
  if (!(v > 0)) throw UsageError(option + " wants " + what + ", got '" + text + "'");
  return v;
}

nlohmann::json islands(Volume& volume, const SegmentationStep& step, const SegmentationSettings& s) {
  IslandRemoval params;
  params.area = step.count;
  params.is_square = s.is_islands_square;
  params.threads = s.threads;
  nlohmann::json facts;
  if (s.island_value) {  // one pass of VTK's filter
    params.island_value = *s.island_value;
    params.replace_value = s.replace_value ? *s.replace_value : (*s.island_value == 0 ? 255.0 : 0.0);
    const IslandRemovalResult r = remove_islands_2d(volume, params);
    facts["island_value"] = params.island_value;
    facts["replace_value"] = params.replace_value;
    facts["islands_replaced"] = r.islands;
    facts["voxels_replaced"] = r.voxels;
    return facts;
  }
  if (volume.kind() != VolumeKind::image)
    throw UsageError("--islands-2d on a labels volume needs --island-value (the label whose small islands go)");
  // A mask: islands of the inside go first, then the holes of the outside are filled.
  params.island_value = mask_inside;
  params.replace_value = 0;
  const IslandRemovalResult specks = remove_islands_2d(volume, params);
  params.island_value = 0;
  params.replace_value = s.replace_value ? *s.replace_value : static_cast<double>(mask_inside);
  const IslandRemovalResult holes = remove_islands_2d(volume, params);
  facts["islands_removed"] = specks.islands;
  facts["island_voxels_removed"] = specks.voxels;
  facts["holes_filled"] = holes.islands;
  facts["hole_voxels_filled"] = holes.voxels;
  return facts;
}

nlohmann::json components_facts(const ComponentResult& r) {
  return {{"components", r.components},
          {"removed_components", r.removed_components},
          {"removed_voxels", r.removed_voxels},
          {"largest", r.largest}};
}

nlohmann::json geometry_facts(const Volume& volume) {
  const GridGeometry& g = volume.geometry();
  return {{"dimensions", {g.size[0], g.size[1], g.size[2]}}, {"spacing", {g.spacing[0], g.spacing[1], g.spacing[2]}}};
}

}  // namespace

const std::vector<StepOption>& step_options() {
  static const std::vector<StepOption> options = {
      {StepKind::label, "label", false,
       "select voxels whose label is L[,L2,...] into a mask (255 inside, 0 outside)"},
      {StepKind::threshold, "threshold", false,
       "select voxels with LO <= value <= HI into a mask (LO:HI; an empty end is unbounded)"},
      {StepKind::islands_2d, "islands-2d", false,
       "per slice, regions of fewer than AREA pixels go: islands of the mask, then its holes (or those of "
       "--island-value)"},
      {StepKind::keep_largest, "keep-largest", true, "keep the largest 3-D connected component"},
      {StepKind::min_component, "min-component", false, "remove 3-D components of fewer than N voxels"},
      {StepKind::close, "close", false, "morphological closing of the mask, radius R voxels (--element)"},
      {StepKind::open, "open", false, "morphological opening of the mask, radius R voxels (--element)"},
      {StepKind::fill_holes, "fill-holes", true, "fill cavities of the mask not joined to the outside"},
      {StepKind::gaussian, "gaussian", false,
       "Gaussian blur SIGMA[,RADIUS_FACTOR] (voxels; kernel radius floor(SIGMA x factor), factor 1.5 by "
       "default), as vtkImageGaussianSmooth"},
      {StepKind::shrink, "shrink", false,
       "average blocks of FX,FY,FZ voxels (or F), as vtkImageShrink3D with AveragingOn"},
      {StepKind::resample, "resample", false,
       "resample to MM millimetre voxels on every axis (trilinear; labels: nearest)"},
  };
  return options;
}

std::optional<StepKind> step_kind_of(const std::string& option) {
  for (const auto& o : step_options())
    if (option == o.name) return o.kind;
  return std::nullopt;
}

SegmentationStep parse_step(const std::string& option, const std::string& value) {
  const auto kind = step_kind_of(option);
  if (!kind) throw std::logic_error("not a segmentation step: --" + option);
  SegmentationStep step;
  step.kind = *kind;
  step.option = option;
  step.value = value;
  const std::string name = "--" + option;
  switch (step.kind) {
    case StepKind::label:
      step.labels = parse_label_list(value, name);
      break;
    case StepKind::threshold:
      step.range = parse_interval(value, name);
      break;
    case StepKind::islands_2d:
      step.count = positive_whole(value, name, "an area of at least 1 pixel");
      break;
    case StepKind::min_component:
      step.count = positive_whole(value, name, "a voxel count of at least 1");
      break;
    case StepKind::close:
    case StepKind::open:
      step.count = positive_whole(value, name, "a radius of at least 1 voxel");
      break;
    case StepKind::gaussian: {
      const auto parts = split_commas(value);
      const std::string what = "SIGMA[,RADIUS_FACTOR], both > 0";
      if (parts.size() > 2) throw UsageError(name + " wants " + what + ", got '" + value + "'");
      step.sigma = positive_decimal(parts[0], name, what);
      if (parts.size() == 2) step.radius_factor = positive_decimal(parts[1], name, what);
      break;
    }
    case StepKind::shrink: {
      const auto parts = split_commas(value);
      const std::string what = "whole factors FX,FY,FZ (or one F), each at least 1";
      if (parts.size() != 1 && parts.size() != 3) throw UsageError(name + " wants " + what + ", got '" + value + "'");
      for (std::size_t a = 0; a < 3; ++a) step.factors[a] = positive_whole(parts[parts.size() == 1 ? 0 : a], name, what);
      break;
    }
    case StepKind::resample:
      step.spacing = positive_decimal(value, name, "a voxel size in mm > 0");
      break;
    case StepKind::keep_largest:
    case StepKind::fill_holes:
      break;
  }
  return step;
}

nlohmann::json apply_step(Volume& volume, const SegmentationStep& step, const SegmentationSettings& s) {
  const std::size_t before = volume.stored_voxels();
  nlohmann::json facts = nlohmann::json::object();
  Morphology morphology{step.count, s.element, s.threads};
  switch (step.kind) {
    case StepKind::label:
      volume = select_labels(volume, step.labels);
      facts["selected"] = volume.stored_voxels();
      break;
    case StepKind::threshold:
      volume = select_interval(volume, step.range);
      facts["selected"] = volume.stored_voxels();
      break;
    case StepKind::islands_2d:
      facts = islands(volume, step, s);
      break;
    case StepKind::keep_largest:
      facts = components_facts(keep_largest_component(volume, s.connectivity));
      break;
    case StepKind::min_component:
      facts = components_facts(remove_small_components(volume, static_cast<std::size_t>(step.count), s.connectivity));
      break;
    case StepKind::close:
    case StepKind::open: {
      const MorphologyResult r = step.kind == StepKind::close ? close_mask(volume, morphology) : open_mask(volume, morphology);
      facts["added"] = r.added;
      facts["removed"] = r.removed;
      break;
    }
    case StepKind::fill_holes: {
      const FillHolesResult r = fill_holes(volume, s.connectivity);
      facts["holes"] = r.holes;
      facts["added"] = r.voxels;
      break;
    }
    case StepKind::gaussian: {
      const GaussianBlur blur{step.sigma, step.radius_factor, s.threads};
      gaussian_blur(volume, blur);
      facts["radius"] = gaussian_radius(blur);
      break;
    }
    case StepKind::shrink:
      shrink_mean(volume, step.factors, s.threads);
      facts.update(geometry_facts(volume));
      break;
    case StepKind::resample:
      resample_isotropic(volume, step.spacing, s.threads);
      facts.update(geometry_facts(volume));
      break;
  }
  facts["voxels_in"] = before;
  facts["voxels_out"] = volume.stored_voxels();
  if (before > 0 && volume.stored_voxels() == 0)
    log::warn("--" + step.option + (step.value.empty() ? "" : " " + step.value) + " left no voxel");
  return facts;
}

std::string step_summary(const SegmentationStep& step, const nlohmann::json& f) {
  auto n = [&](const char* key) { return std::to_string(f.at(key).get<std::size_t>()); };
  switch (step.kind) {
    case StepKind::label:
    case StepKind::threshold:
      return n("selected") + " voxels selected";
    case StepKind::islands_2d:
      if (f.contains("islands_replaced"))
        return n("islands_replaced") + " islands of " + cli::format_number(f.at("island_value").get<double>()) + " (" +
               n("voxels_replaced") + " voxels) replaced by " + cli::format_number(f.at("replace_value").get<double>());
      return n("islands_removed") + " islands (" + n("island_voxels_removed") + " voxels) removed, " + n("holes_filled") +
             " holes (" + n("hole_voxels_filled") + " voxels) filled";
    case StepKind::keep_largest:
    case StepKind::min_component:
      return n("components") + " components, " + n("removed_components") + " removed (" + n("removed_voxels") +
             " voxels)";
    case StepKind::close:
    case StepKind::open:
      return n("added") + " voxels added, " + n("removed") + " removed";
    case StepKind::fill_holes:
      return n("holes") + " cavities filled (" + n("added") + " voxels)";
    case StepKind::gaussian:
      return "kernel radius " + std::to_string(f.at("radius").get<int>()) + ", " + n("voxels_out") + " voxels stored";
    case StepKind::shrink:
    case StepKind::resample: {
      const auto& d = f.at("dimensions");
      return std::to_string(d[0].get<int>()) + " x " + std::to_string(d[1].get<int>()) + " x " +
             std::to_string(d[2].get<int>()) + " voxels of " + cli::format_number(f.at("spacing")[0].get<double>()) + " x " +
             cli::format_number(f.at("spacing")[1].get<double>()) + " x " +
             cli::format_number(f.at("spacing")[2].get<double>()) + " mm, " + n("voxels_out") + " stored";
    }
  }
  return {};
}

}  // namespace core
