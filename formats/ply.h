#pragma once
//! \file PLY surfaces (Stanford polygon format): reader and writer.
//!
//! The reader accepts ASCII, binary_little_endian and binary_big_endian files as VTK, MeshLab
//! (VCGLIB), OpenMesh, CGAL and others write them: any vertex property order and scalar type, faces
//! as lists named `vertex_indices` or `vertex_index` (polygons are fan-triangulated), optional
//! per-vertex `quality` and per-face `region` / `region2`. Every other property and element is
//! skipped. Coordinates are taken as millimetres.
//!
//! The writer writes one canonical form (CONTRACT.md, "Surfaces"):
//! \code
//! ply
//! format binary_little_endian 1.0        (or: format ascii 1.0)
//! comment <provenance>                   (when given)
//! element vertex N
//! property float x                       (or double, for x, y and z)
//! property float y
//! property float z
//! property double quality                (when the mesh has quality)
//! element face M
//! property list uchar int vertex_indices
//! property int region                    (when the mesh has regions)
//! property int region2                   (when the mesh has region2)
//! end_header
//! \endcode

#include <istream>
#include <ostream>
#include <string>

#include "libcore/surface/surface_mesh.h"

namespace formats {

struct PlyWriteOptions {
  bool is_ascii = false;    //!< text instead of binary little-endian
  bool use_double = false;  //!< xyz as double instead of float
  std::string provenance;   //!< written as one `comment` line (newlines become spaces); none if empty
};

//! \brief Reads a PLY surface from a stream positioned at its first byte ("ply").
//! \param name names the input in error locations (a path, or "stdin")
//! \return points in millimetres, triangles (polygons fan-triangulated, region copied to each
//!   triangle), region/region2 when the file has them, quality when the vertices have it
//! \throw core::ParseError for malformed data, with the line (header, ASCII body) or the byte
//!   offset (binary body): bad magic, unsupported format, unknown types, truncated data, element
//!   counts the file cannot hold, negative list counts, faces with fewer than 3 vertices,
//!   vertex indices out of range, NaN or infinite coordinates
//! \throw core::InputError when the stream cannot be read
//! \bug Data after the last declared element is ignored. Repeated indices within a face (e.g.
//!   `3 1 1 2`) are kept; finding degenerate triangles is surfcheck's job.
core::SurfaceMesh read_ply(std::istream& in, const std::string& name);

//! \brief Reads a PLY file; "-" reads stdin (named "stdin" in errors).
//! \throw core::InputError when the file is missing, a folder or unreadable; otherwise as read_ply
core::SurfaceMesh read_ply_file(const std::string& path);

//! \brief Writes `mesh` in the canonical form above. Numbers in ASCII round-trip exactly (shortest
//!   representation); binary is little-endian on any host. The same mesh gives the same bytes.
//! \pre region and region2 are empty or have one value per triangle; quality is empty or has one
//!   value per vertex
//! \throw core::ProcessingError, before anything is written, if the mesh breaks the preconditions,
//!   refers to a vertex that does not exist, has a NaN/infinite coordinate or, with float xyz, a
//!   coordinate beyond float range
//! \throw core::OutputError if the stream fails
void write_ply(const core::SurfaceMesh& mesh, std::ostream& out, const PlyWriteOptions& options);

//! \brief Writes `mesh` to `path` through core::io::AtomicOutput: the file appears complete or not
//!   at all, and a previous file of that name stays untouched on failure. "-" writes stdout
//!   (binary is refused when stdout is a terminal).
//! \throw core::OutputError naming `path` if it cannot be written; core::ProcessingError as write_ply
void write_ply_file(const core::SurfaceMesh& mesh, const std::string& path, const PlyWriteOptions& options);

}  // namespace formats
