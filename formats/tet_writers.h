#pragma once
//! \file The one table of tet-mesh writers, keyed by the output's extension.
//!
//! Every tool that writes a tet mesh (surf2tet, vol2tet, meshconvert, tet2fem)
//! goes through it, so
//! `-o x.inp`, `-o x.msh` or `-o x.1` work alike everywhere. A new format is
//! one file in formats/ plus one line in the table (tet_writers.cpp). An
//! extension the table does not know names a TetGen basename (X.1 -> X.1.node,
//! X.1.ele, X.1.face).

#include <string>
#include <vector>

#include "libcore/fem/fe_model.h"
#include "libcore/io/atomic_output.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

struct TetWriteOptions {
  bool is_ascii = false;                                            //!< legacy VTK: ASCII instead of binary
  std::string provenance;                                           //!< medmesh version and command line, stated where
                                                                    //!< the format allows
  int first_index = 1;                                              //!< TetGen files' index base (0 or 1)
  core::fem::UnitSystem units = core::fem::UnitSystem::millimetre;  //!< decks: coordinates scaled to it
  std::string msh_version = "4.1";                                  //!< Gmsh: "4.1" or "2.2"
  //! Decks (.inp, .bdf): reals that did not fit their field exactly and were rounded (a warning says
  //! so too) are added here, when given, for the caller's report.
  std::size_t* rounded_reals = nullptr;
  //! Decks (.inp, .bdf): threads formatting the text's pieces; the bytes are the same for any count.
  int threads = 1;
};

//! Writes `mesh` into `outputs` (the files it adds are committed by the
//! caller). `model` is the mesh's FE model for formats that write sets,
//! surfaces or materials, nullptr for the others.
using TetWriterFunction = void (*)(const core::TetMesh& mesh, const core::fem::FeModel* model, const std::string& path,
                                   core::io::OutputSet& outputs, const TetWriteOptions& options);

struct TetWriter {
  const char* extension;  //!< ".inp"; TetGen's entries are ".node", ".ele" and ".face"
  const char* name;       //!< "Abaqus/CalculiX", for help and messages
  bool needs_model;       //!< writes sets, surfaces or materials (a
                          //!< core::fem::FeModel)
  TetWriterFunction write;
};

//! The table, in the order help and messages list it.
const std::vector<TetWriter>& tet_writers();

//! The writer of `path`'s extension ("-" = legacy VTK on stdout), or nullptr
//! when the table has none.
const TetWriter* find_tet_writer(const std::string& path);

//! ".inp (Abaqus/CalculiX), .bdf (Nastran), ...": the table for help texts and
//! error messages.
std::string tet_writer_list();

//! \brief Writes `model`'s mesh to `path` in the format of its extension
//! (TetGen basename when the
//!   extension is unknown), adding the files to `outputs`; the caller commits
//!   them.
//! \return the files written
//! \throw core::UsageError for a format that cannot take the mesh,
//! core::OutputError when writing fails
std::vector<std::string> write_tet_mesh(const core::fem::FeModel& model, const std::string& path,
                                        core::io::OutputSet& outputs, const TetWriteOptions& options);

//! As above, building the FE model (the mesh's regions and region names, no
//! materials) when the format needs one.
std::vector<std::string> write_tet_mesh(const core::TetMesh& mesh, const std::string& path,
                                        core::io::OutputSet& outputs, const TetWriteOptions& options);

//! As above, committing the files: they appear whole or not at all.
std::vector<std::string> write_tet_mesh(const core::TetMesh& mesh, const std::string& path,
                                        const TetWriteOptions& options);

//! How a mesher (surf2tet, vol2tet) reads its -o: a TetGen basename, for which
//! it writes BASENAME.node/.ele/.face and its side outputs (BASENAME.vtk, ...),
//! or one file of another format.
struct MesherOutput {
  bool is_tetgen = true;  //!< no known extension, or .node/.ele/.face/.vtk
                          //!< naming the basename
  std::string basename;   //!< -o without the extension: where side outputs go
                          //!< (BASENAME.surf.ply)
  std::string path;       //!< the file to write when !is_tetgen
};
//! \throw core::UsageError for "-": a mesher writes several files
MesherOutput mesher_output(const std::string& output);

}  // namespace formats
