#pragma once
//! \file A finite-element model of a tet mesh: what every solver deck writer
//! needs, computed once.
//!
//! Regions (one per tet label) with names and materials, their element sets,
//! each region's outer boundary faces, the faces between two regions, and the
//! face numbering of Abaqus that the decks use. Node sets are derived on demand
//! (nodes_of), one at a time, to keep memory low on big meshes. Set names
//! follow the deck contract: TISSUE_<name>, SURF_<name>, IFACE_<a>_<b>, node
//! sets N + name.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "libcore/tetmesh/tet_mesh.h"

namespace core::fem {

//! The unit system of a deck. Coordinates of core::TetMesh are millimetres;
//! with `metre` they are scaled by 1e-3 when written. Material values are taken
//! as given, in the deck's units.
enum class UnitSystem { millimetre, metre };

//! "mm, N, MPa, t/mm^3" or "m, N, Pa, kg/m^3": what a deck's header states.
std::string units_text(UnitSystem units);
//! Factor from the mesh's millimetres to the deck's length unit (1 or 1e-3).
double length_scale(UnitSystem units);

//! Linear isotropic elastic material.
struct Material {
  std::string name;           //!< used for the deck's material names (sanitised like set names)
  double youngs_modulus = 0;  //!< E, in the deck's stress unit (MPa by default)
  double poisson_ratio = 0;   //!< nu, in (-1, 0.5)
  double density = 0;         //!< mass density in the deck's unit (t/mm^3 by default); 0 = not given
};

//! \throw UsageError if E <= 0 (or not finite), nu is outside (-1, 0.5), or the
//! density is negative;
//!   `what` names the material in the message (e.g. "label 3")
void check_material(const Material& material, const std::string& what);

//! A face of a tet as Abaqus numbers them: `face` 0..3 is S1..S4.
struct FaceRef {
  std::int32_t element;  //!< 0-based tet index
  std::int32_t face;     //!< 0..3 = S1..S4
};

//! Corners (0-based, in the mesh's VTK/Abaqus corner order) of face S1..S4, as
//! Abaqus lists them: S1 = 1-2-3, S2 = 1-4-2, S3 = 2-4-3, S4 = 3-4-1. Listed in
//! this order the face's normal points into a positively oriented tet;
//! outward_face_nodes() reverses it.
inline constexpr std::array<std::array<int, 3>, 4> kAbaqusTetFaces = {{{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}}};

//! Nodes of a face with its normal pointing out of the tet: the 3 corners, and
//! for a 10-node tet the midside nodes of edges c0-c1, c1-c2, c2-c0 (the order
//! of VTK_QUADRATIC_TRIANGLE, Gmsh's 6-node triangle and FEBio's tri6). Returns
//! the count (3 or 6).
int outward_face_nodes(const TetMesh& mesh, FaceRef face, std::array<int, 6>& nodes);

//! Index (0..5) into TetMesh::midside of the edge between corners a and b.
int midside_edge(int a, int b);

//! The elements of one label.
struct Region {
  int label = 0;
  std::string name;       //!< name used in set names: from the label table, else the
                          //!< label number
  int material = -1;      //!< index into FeModel::materials, -1 = none
  std::size_t first = 0;  //!< its elements are FeModel::elements[first, first + count)
  std::size_t count = 0;
  std::string element_set() const { return "TISSUE_" + name; }
};

//! Faces grouped under one set name: a region's outer boundary (SURF_<name>,
//! faces of that region's tets that no other tet shares), one connected piece
//! of it (SURF_<name>_<k>, pieces ordered by decreasing area, written only when
//! the boundary has several pieces), or the interface between regions a < b
//! (IFACE_<a>_<b>, the faces of a's tets, so normals point from a into b).
struct FaceSet {
  std::string name;
  int region = -1;             //!< index into FeModel::regions (region a for an interface)
  int other_region = -1;       //!< region b for an interface, -1 otherwise
  double area = 0;             //!< mm^2
  std::vector<FaceRef> faces;  //!< sorted by element, then face
  int piece = 0;               //!< k of SURF_<name>_<k>; 0 for a whole boundary or an interface
  bool is_interface() const { return other_region >= 0; }
};

//! Elements sharing a material when materials are given per element (e.g.
//! mapped from an image): the set MAT_<material name> that a solid section
//! assigns the material to.
struct MaterialSet {
  std::string name;                    //!< "MAT_" + sanitised material name
  int material = -1;                   //!< index into FeModel::materials
  std::vector<std::int32_t> elements;  //!< ascending
};

struct FeModel {
  const TetMesh* mesh = nullptr;
  std::vector<Region> regions;               //!< ascending label
  std::vector<std::int32_t> elements;        //!< tet indices grouped by region (ascending within a region)
  std::vector<std::int32_t> element_region;  //!< per tet: index into regions
  std::vector<Material> materials;
  //! Per tet: index into materials, when materials are given per element; empty
  //! = per region.
  std::vector<std::int32_t> element_material;
  std::vector<MaterialSet> material_sets;  //!< one per used material when element_material is set
  std::vector<FaceSet> boundaries;         //!< per region: SURF_<name> then its pieces SURF_<name>_<k>
  std::vector<FaceSet> interfaces;         //!< IFACE_<a>_<b>, ascending (a, b)
  std::size_t inverted_elements = 0;       //!< tets of non-positive volume (decks need positive ones)
  std::size_t nonmanifold_faces = 0;       //!< faces shared by more than two tets (counted, not set)

  bool has_materials() const { return !materials.empty(); }
  //! Whether materials come per element (material_sets) rather than per region.
  bool has_element_materials() const { return !element_material.empty(); }
  //! The material of tet `t`, or -1.
  int material_of(std::size_t t) const;
};

//! What build_fe_model needs besides the mesh.
struct ModelSpec {
  std::map<int, std::string> names;   //!< label -> region name (else mesh.region_names, else the number)
  std::map<int, Material> materials;  //!< label -> material; empty = a model without materials
  //! Per-element materials (e.g. binned from an image): per tet an index into
  //! element_materials. When set, `materials` is ignored and every region gets
  //! the materials of its elements.
  std::vector<std::int32_t> element_material;
  std::vector<Material> element_materials;
  bool with_faces = true;  //!< compute boundaries and interfaces (false: element sets only)
  //! Most faces held at once while matching faces (16 bytes each; more passes over the tets when
  //! fewer), shared among the threads: 2^19, 8 MiB, makes a 2.7M-tet mesh 21 passes on one thread.
  std::size_t face_pass_entries = std::size_t{1} << 19;
  //! Threads for the face passes, the regions' boundaries and the volume checks; the model is the
  //! same for any count.
  int threads = 1;
};

//! \brief Regions, element sets, boundary and interface faces of `mesh`; `mesh`
//! must outlive the model. A mesh without a region attribute is one region of
//! label 1. Names are sanitised for solvers (letters, digits and '_'; others
//! become '_'), made unique by appending _<label>. \throw InputError if a
//! region attribute is not an integer, if materials are given and a region
//!   has none (naming the label), or if element_material does not match the
//!   mesh
//! \throw UsageError if a material is invalid (check_material)
FeModel build_fe_model(const TetMesh& mesh, const ModelSpec& spec);

//! Sorted, unique 0-based node indices (midside nodes included) of a region's
//! elements.
std::vector<std::int32_t> nodes_of(const FeModel& model, const Region& region);
//! Sorted, unique 0-based node indices (midside nodes included) of a face set.
std::vector<std::int32_t> nodes_of(const FeModel& model, const FaceSet& faces);

//! Region names from a volume's metadata: "segment.<label>" = name (dcm2vol
//! keeps a segmentation's segment names so); other entries are ignored.
std::map<int, std::string> segment_names(const std::map<std::string, std::string>& metadata);

//! `text` as a solver-safe name: letters, digits and '_' kept, anything else
//! '_'; "" becomes "_".
std::string sanitise_name(const std::string& text);

}  // namespace core::fem
