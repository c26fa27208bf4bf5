#pragma once
//! \file tet2fem's options and run, shared by its two programs: tet2fem, which links no image
//! reader, and tet2fem-image, which adds the --image step (OpenVDB, GDCM and the other volume
//! readers). A run without --image so never loads those libraries: their relocations alone cost
//! about 30 MiB of resident memory and some 30 ms at start-up.

#include <memory>

#include "libcore/cli/args.h"
#include "libcore/cli/report.h"
#include "libcore/cli/spec.h"
#include "libcore/fem/fe_model.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace tet2fem {

core::cli::Spec spec();

//! Per-element materials mapped from an image, applied once the mesh is read.
class ImageStep {
 public:
  virtual ~ImageStep() = default;
  //! Fills spec.element_material(s) for `mesh`; returns the report's "image_materials".
  virtual nlohmann::json apply(const core::TetMesh& mesh, core::fem::ModelSpec& spec) const = 0;
};

//! Checks the image options before the mesh is read: the step, or none when --image is not given.
using ImageStepFactory = std::unique_ptr<ImageStep> (*)(const core::cli::Args& args);

//! Reads the mesh, builds the FE model and writes the deck.
void run(const core::cli::Args& args, core::cli::Report& report, ImageStepFactory image_step);

}  // namespace tet2fem
