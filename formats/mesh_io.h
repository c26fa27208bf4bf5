#pragma once
//! \file Reading and writing meshes by file name: the tables that map extensions to formats (tet-mesh
//! writers: formats/tet_writers.h).
//!
//! Tet meshes: TetGen basenames ("X.1", "X.1.ele", "X.1.node", "X.1.face"), legacy VTK ".vtk",
//! VTK XML ".vtu". Surfaces: ".ply". "-" reads stdin, recognising the format from its first bytes
//! (PLY "ply", legacy VTK "# vtk", VTU "<?xml"/"<VTKFile").

#include <string>
#include <vector>

#include "formats/tet_writers.h"
#include "formats/vtk_legacy.h"
#include "libcore/surface/surface_mesh.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

struct TetReadOptions {
  bool with_faces = true;  //!< TetGen: read BASE.face (false when the caller computes its own faces)
  int threads = 1;         //!< TetGen: 2 or more parse BASE.node beside BASE.ele
};

//! \param fields when set, receives the per-tet cell arrays of VTK inputs (TetGen inputs give none)
//! \throw core::InputError for an unknown extension, a missing file, or anything the format's reader rejects
core::TetMesh read_tet_mesh(const std::string& path, std::vector<CellField>* fields = nullptr,
                            const TetReadOptions& options = {});

//! \throw core::InputError for an unknown extension, a missing file, or anything the reader rejects
core::SurfaceMesh read_surface(const std::string& path);

struct SurfaceWriteOptions {
  bool is_ascii = false;
  std::string provenance;
};
//! Writes a surface by extension (.ply, or .vtk polydata; "-" = binary PLY on stdout), atomically.
//! \throw core::UsageError for an unknown extension, core::OutputError when writing fails
void write_surface(const core::SurfaceMesh& mesh, const std::string& path, const SurfaceWriteOptions& options);

//! Whether `path` names a tet mesh by its extension (.ele, .node, .face, .vtu, .vtk) rather than a surface.
bool is_tet_mesh_path(const std::string& path);

//! Lower-case extension with its dot (".ele"), or "" when the name has none.
std::string extension_of(const std::string& path);

//! The basename a mesher's -o names ("spleen.1" from "spleen.1", "spleen.1.node", ".ele", ".face" or
//! ".vtk"), to which the .node/.ele/.face/.vtk outputs are added.
//! \throw core::UsageError for "-": stdout cannot hold several files
std::string tet_mesh_basename(const std::string& output);

}  // namespace formats
