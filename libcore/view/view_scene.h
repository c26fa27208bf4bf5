#pragma once
//! \file What a viewer page shows, prepared for it: volumes, surfaces and tet
//! meshes as typed arrays (the page decodes them into WebGL buffers and canvas
//! images) plus a JSON description that names the arrays. Nothing here knows
//! HTML; formats/meshview_page writes the page.
//!
//! Measures of tets are computed here (libcore/tetmesh/tet_quality), so the page shows
//! the numbers tetquality reports; a compact page computes them itself, with the same formulas.

#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "libcore/cli/progress.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/tet_mesh.h"
#include "libcore/volume/dense_volume.h"

namespace core {

//! Element types as JavaScript's typed arrays name them (Uint8Array ...).
enum class ArrayType { u8, u16, u32, i16, i32, f32 };
//! "u8", "u16", "u32", "i16", "i32", "f32".
const char* name_of(ArrayType type);

//! A little-endian typed array.
struct TypedArray {
  ArrayType type = ArrayType::u8;
  std::vector<std::uint8_t> bytes;
  std::size_t count = 0;  //!< elements (once decoded)
  //! How `bytes` hold the elements: "" as they are; "first-use" or "delta", LEB128 varints (see
  //! encode_first_use and encode_delta), decoded by the page into `count` elements of `type`.
  std::string encoding;
  //! Not needed for the first picture (a mesh's interior: tets, measures, fields): the page decodes
  //! it only when a clip or threshold needs it.
  bool is_deferred = false;
};

//! A scalar or vector per point or per tet (e.g. an FE displacement).
struct MeshField {
  std::string name;
  bool is_point = false;  //!< per point, else per tet
  int components = 1;
  std::vector<double> values;  //!< n x components
};

//! \brief Indices as varints of (largest index so far + 1 - index): 0 for a point used for the first
//! time, small for one used recently. \pre every index is at most the largest before it + 1 (points
//! numbered by first use, spatially_ordered)
TypedArray encode_first_use(const std::vector<std::uint32_t>& indices);
//! Values as varints of the zigzag-coded difference from the value before (the first from 0).
TypedArray encode_delta(const std::vector<std::uint32_t>& values);

struct SceneOptions {
  int threads = 1;
  //! Meshes with more tets than this are shipped compactly (the page says so): tets along a
  //! space-filling curve and points by first use (spatially_ordered), tets and boundary triangles
  //! as varints; measures not shipped ("computed": the page computes them with tet_quality's
  //! formulas when first needed); the file's point numbers kept for picks. Nothing is left out:
  //! the interior is decoded by the page only when a clip or threshold needs it.
  std::size_t compact_above_tets = 1000000;
};

class ViewScene {
 public:
  explicit ViewScene(SceneOptions options = {}) : options_(options) {}

  //! A scan (grey values, window from its 1st/99th percentile) or a label map
  //! (run-length coded).
  void add_volume(const DenseVolume& volume, const std::string& name);
  //! A triangle surface; its per-face `region` (and `region2`) are the regions
  //! it shows.
  void add_surface(const SurfaceMesh& mesh, const std::string& name);
  //! A tet mesh: points, tets, labels, the boundary and interfaces
  //! (tet_boundary), every tet's minimum and maximum dihedral angle, alpha and
  //! volume, and `fields`. \throw InputError if the mesh has no tets, a tet
  //! names a missing point, or a field has the wrong size
  void add_tet_mesh(const TetMesh& mesh, const std::vector<MeshField>& fields, const std::string& name,
                    Progress progress = {});

  //! Names for labels (from a label table or the volume's "segment.<label>"
  //! metadata); others keep "label N".
  void name_label(int label, const std::string& name) { names_[label] = name; }

  //! The page's description: "volumes", "surfaces", "meshes", "regions" (label,
  //! name, colour and counts), "notes" (what was reduced), "bounds" (of the meshes and surfaces, mm). Array
  //! references are indices into arrays().
  nlohmann::json description() const;
  const std::vector<TypedArray>& arrays() const { return arrays_; }

 private:
  int add_array(TypedArray array, bool is_deferred = false);
  int add_labels(const std::vector<int>& labels, bool is_deferred = false);

  SceneOptions options_;
  nlohmann::json volumes_ = nlohmann::json::array(), surfaces_ = nlohmann::json::array(),
                 meshes_ = nlohmann::json::array(), notes_ = nlohmann::json::array();
  std::vector<TypedArray> arrays_;
  std::map<int, std::string> names_;
  struct Counts {
    std::size_t tets = 0, triangles = 0, voxels = 0;
  };
  std::map<int, Counts> counts_;
  double bounds_[6] = {1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  void grow_bounds(const Vec3& p);
};

//! Display colour of a label (0xRRGGBB): a fixed table of distinct hues, the
//! same in every page.
std::uint32_t label_colour(int label);

}  // namespace core
