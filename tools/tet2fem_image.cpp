// tet2fem-image: tet2fem with its --image step, per-element materials mapped from a CT image.
// tet2fem runs it in its own place when --image is given (tet2fem_deck.h says why there are two).

#include <algorithm>
#include <memory>
#include <optional>

#include "formats/volume_io.h"
#include "libcore/cli/tool_main.h"
#include "libcore/errors.h"
#include "libcore/fem/image_material.h"
#include "libcore/io/log.h"
#include "tools/tet2fem_deck.h"

namespace {

// --image/--density/--modulus, checked before the mesh is read; none when --image is not given.
std::optional<core::ImageMaterialParams> image_material_params(const core::cli::Args& args) {
  const bool has_law = args.given("density") || args.given("modulus");
  if (!args.given("image")) {
    if (has_law) throw core::UsageError("--density and --modulus need --image");
    return std::nullopt;
  }
  if (!args.given("density") || !args.given("modulus")) throw core::UsageError("--image needs --density and --modulus");
  if (args.given("materials") || !args.list("material").empty())
    throw core::UsageError("--image gives every element its material: it excludes --material and --materials");
  core::ImageMaterialParams params;
  params.density = core::parse_density_law(args.get<std::string>("density"));
  params.modulus = core::parse_modulus_law(args.get<std::string>("modulus"));
  params.bins = args.get<int>("bins");
  params.threads = args.threads();
  return params;
}

// Per-element materials from the image, binned; the bin table for the report.
nlohmann::json apply_image_materials(const core::cli::Args& args, const core::ImageMaterialParams& params,
                                     const core::TetMesh& mesh, core::fem::ModelSpec& spec) {
  const std::string path = args.get<std::string>("image");
  formats::VolumeInputOptions read;
  read.read.kind = formats::KindRequest::image;
  const core::Volume image = formats::read_volume_input({path}, read).volume;
  core::ImageMaterials m;
  try {
    m = core::map_image_materials(mesh, image, params);
  } catch (const core::InputError& e) {
    throw core::InputError(e.what(), {path});
  }
  // The laws give g/cm^3; decks hold t/mm^3 (mm, N, MPa) or kg/m^3 (m, N, Pa).
  const double density_scale = args.get<std::string>("units") == "m" ? 1e3 : 1e-9;
  const double nu = args.get<double>("poisson");
  nlohmann::json bins = nlohmann::json::array();
  for (std::size_t b = 0; b < m.bins.size(); ++b) {
    const core::MaterialBin& bin = m.bins[b];
    core::fem::Material material;
    material.name = "IMAGE_" + std::to_string(b + 1);
    material.youngs_modulus = bin.youngs_modulus;
    material.poisson_ratio = nu;
    material.density = bin.density * density_scale;
    core::fem::check_material(material, "image bin " + std::to_string(b + 1));
    spec.element_materials.push_back(material);
    bins.push_back({{"material", material.name},
                    {"E_min", bin.e_low},
                    {"E_max", bin.e_high},
                    {"E", bin.youngs_modulus},
                    {"density_g_cm3", bin.density},
                    {"elements", bin.elements}});
  }
  spec.element_material = m.bin;
  spec.materials.clear();
  if (m.density_clamped > 0)
    core::log::warn(std::to_string(m.density_clamped) + " elements have a density below " +
                    std::to_string(params.min_density) + " g/cm^3 and were raised to it");
  const auto [e_min, e_max] = std::minmax_element(m.modulus.begin(), m.modulus.end());
  return {{"image", path},
          {"density_law", args.get<std::string>("density")},
          {"modulus_law", args.get<std::string>("modulus")},
          {"samples", m.samples},
          {"density_clamped", m.density_clamped},
          {"element_E", {{"min", *e_min}, {"max", *e_max}}},
          {"bins", bins}};
}

class ImageMaterialStep : public tet2fem::ImageStep {
 public:
  ImageMaterialStep(const core::cli::Args& args, const core::ImageMaterialParams& params)
      : args_(args), params_(params) {}
  nlohmann::json apply(const core::TetMesh& mesh, core::fem::ModelSpec& spec) const override {
    return apply_image_materials(args_, params_, mesh, spec);
  }

 private:
  const core::cli::Args& args_;
  core::ImageMaterialParams params_;
};

std::unique_ptr<tet2fem::ImageStep> image_step(const core::cli::Args& args) {
  const std::optional<core::ImageMaterialParams> params = image_material_params(args);
  if (!params) return nullptr;
  return std::make_unique<ImageMaterialStep>(args, *params);
}

void run(const core::cli::Args& args, core::cli::Report& report) { tet2fem::run(args, report, image_step); }

}  // namespace

CORE_TOOL_MAIN(tet2fem::spec, run)
