#pragma once
//! \file TetGen 1.5 text formats: meshes (.node, .ele, .face) and piecewise linear complexes (.poly,
//! .smesh).
//!
//! Readers accept what TetGen accepts, minus its silent guesses: '#' starts a comment anywhere,
//! blank lines are skipped, fields are separated by blanks or commas, CRLF line ends are fine. The
//! first index of the node list (0 or 1) fixes the base of every index in the files that follow it.
//! Headers must have the field counts the TetGen manual lists, every record must have the fields its
//! header announces, record indices must count up from the base, and coordinates must be finite.
//! Writers write one canonical form: an optional provenance comment, then the header and one record
//! per line, numbers in the shortest form that reads back to the same double.

#include <iosfwd>
#include <string>

#include "libcore/io/atomic_output.h"
#include "libcore/tetmesh/plc.h"
#include "libcore/tetmesh/tet_mesh.h"

namespace formats {

struct TetgenWriteOptions {
  std::string provenance;  //!< written as '# ...' comment lines (one per line of text); empty = none
  int first_index = 1;     //!< index base of the written files, 0 or 1
};

struct TetgenReadOptions {
  bool with_faces = true;  //!< read BASE.face when it exists (a solver deck computes its own faces)
  int threads = 1;         //!< 2 or more: BASE.node is parsed on a thread of its own beside BASE.ele
};

//! \brief Reads a TetGen mesh: BASE.node and BASE.ele, and BASE.face when that file exists.
//! \param path "X.1" or any of "X.1.node", "X.1.ele", "X.1.face"
//! \return points, point attributes and markers, tets (0-based; the edge nodes of 10-node tets in
//!   TetMesh::midside, converted from TetGen's -o2 order to VTK's), tet attributes (attribute 0 is the region with -A),
//!   faces and face markers
//! \throw core::InputError naming the missing file when .node or .ele cannot be opened
//! \throw core::ParseError with file and line for malformed content (see the file comment)
core::TetMesh read_tetgen_mesh(const std::string& path, const TetgenReadOptions& options = {});

//! \brief Reads a .node stream into mesh.points, point_attributes and point_marker.
//! \param name the file name used in error messages
//! \param[out] first_index the index base found on the first node (0 or 1; 1 when there are none)
//! \throw core::ParseError for a malformed header or record, a dimension other than 3, a first index
//!   other than 0 or 1, an index out of sequence, a non-finite coordinate or a truncated file
void read_tetgen_node(std::istream& in, const std::string& name, core::TetMesh& mesh, int& first_index);

//! \brief Reads a .ele stream into mesh.tets and tet_attributes, and mesh.midside for 10-node tets.
//! \pre mesh.points holds the mesh's nodes (read_tetgen_node), so that indices can be checked
//! \throw core::ParseError as read_tetgen_node, and for a tet naming a node that does not exist
void read_tetgen_ele(std::istream& in, const std::string& name, int first_index, core::TetMesh& mesh);

//! \brief Reads a .face stream into mesh.faces and face_marker. Records may carry the 3 extra nodes
//!   of -o2 (dropped) and the 2 adjacent tets of -nn (ignored).
//! \pre mesh.points holds the mesh's nodes
//! \throw core::ParseError as read_tetgen_ele
void read_tetgen_face(std::istream& in, const std::string& name, int first_index, core::TetMesh& mesh);

//! \brief Writes mesh.points (mm), point attributes and markers as a .node file.
//! \throw core::UsageError if options.first_index is not 0 or 1
//! \throw core::OutputError if the attribute or marker arrays do not match the point count
void write_tetgen_node(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options);

//! \brief Writes mesh.tets (4 nodes each, or 10 in TetGen's -o2 order for a quadratic mesh) and tet
//!   attributes as a .ele file.
//! \throw core::UsageError if options.first_index is not 0 or 1
//! \throw core::OutputError if a tet names a point that does not exist or the attributes do not match
void write_tetgen_ele(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options);

//! \brief Writes mesh.faces and face markers as a .face file.
//! \throw as write_tetgen_ele
void write_tetgen_face(const core::TetMesh& mesh, std::ostream& out, const TetgenWriteOptions& options);

//! \brief Adds BASENAME.node, BASENAME.ele and, when mesh.faces is not empty, BASENAME.face to
//!   `outputs` and writes them; the caller commits the set, so a failure leaves no file behind.
//! \throw as the single-file writers, and core::OutputError if an output cannot be created
void write_tetgen_mesh(const core::TetMesh& mesh, const std::string& basename, core::io::OutputSet& outputs,
                       const TetgenWriteOptions& options);

//! \brief Reads a .poly file (nodes, facets of polygons with holes, volume holes, regions).
//!   When its node list is empty the nodes come from the .node file of the same basename.
//!   The hole and region sections may be missing at the end of the file. A region without a
//!   maximum volume gets -1 (TetGen itself would reuse the attribute as the volume bound).
//! \throw core::InputError if the file (or the needed .node file) cannot be opened
//! \throw core::ParseError for malformed content, with file and line
core::Plc read_poly(const std::string& path);

//! \brief Reads a .smesh file: as .poly, but each facet is one polygon `n i1 .. in [marker]`.
//! \throw as read_poly
core::Plc read_smesh(const std::string& path);

//! \brief Writes a PLC as a .poly file (all four parts, nodes included).
//! \throw core::UsageError if options.first_index is not 0 or 1
//! \throw core::OutputError if a polygon names a point that does not exist or is empty
void write_poly(const core::Plc& plc, std::ostream& out, const TetgenWriteOptions& options);

//! \brief Writes a PLC as a .smesh file.
//! \throw as write_poly, and core::OutputError for a facet with several polygons or with holes,
//!   which .smesh cannot hold
void write_smesh(const core::Plc& plc, std::ostream& out, const TetgenWriteOptions& options);

}  // namespace formats
