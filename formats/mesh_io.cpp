#include "formats/mesh_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <iostream>
#include <sstream>

#include "formats/inp_reader.h"
#include "formats/ply.h"
#include "formats/tetgen.h"
#include "formats/vtu.h"
#include "libcore/errors.h"

namespace formats {
namespace {

using TetReader = std::function<core::TetMesh(const std::string&, std::vector<CellField>*)>;
using StreamTetReader = std::function<core::TetMesh(std::istream&, const std::string&, std::vector<CellField>*)>;

struct TetFormat {
  const char* extension;
  const char* magic;  // first bytes on stdin, or nullptr when the format cannot stream
  TetReader read_file;
  StreamTetReader read_stream;
};

core::TetMesh read_tetgen_file(const std::string& path, std::vector<CellField>*) { return read_tetgen_mesh(path); }
core::TetMesh read_inp(const std::string& path, std::vector<CellField>*) { return read_inp_file(path); }

const std::vector<TetFormat>& tet_formats() {
  static const std::vector<TetFormat> table = {
      {".ele", nullptr, read_tetgen_file, nullptr},  {".node", nullptr, read_tetgen_file, nullptr},
      {".face", nullptr, read_tetgen_file, nullptr}, {".vtk", "# vtk", read_vtk_file, read_vtk},
      {".vtu", "<", read_vtu_file, read_vtu},        {".inp", nullptr, read_inp, nullptr},
  };
  return table;
}

bool is_file(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

std::string extension_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string tet_mesh_basename(const std::string& output) {
  if (output == "-") throw core::UsageError("-o names a basename for several files; stdout cannot hold them");
  for (const char* ext : {".node", ".ele", ".face", ".vtk"})
    if (extension_of(output) == ext) return output.substr(0, output.size() - std::string(ext).size());
  return output;
}

core::TetMesh read_tet_mesh(const std::string& path, std::vector<CellField>* fields, const TetReadOptions& options) {
  if (path == "-") {
    // The whole of stdin is read once, so that the format's magic bytes can be looked at first.
    std::ostringstream buffer;
    buffer << std::cin.rdbuf();
    const std::string data = buffer.str();
    for (const auto& format : tet_formats()) {
      if (!format.magic || !format.read_stream) continue;
      if (data.compare(0, std::string(format.magic).size(), format.magic) == 0) {
        std::istringstream in(data);
        return format.read_stream(in, "stdin", fields);
      }
    }
    throw core::InputError("stdin is neither legacy VTK nor VTU (TetGen meshes must be read from files)", {"stdin"});
  }
  const std::string ext = extension_of(path);
  TetgenReadOptions tetgen;
  tetgen.with_faces = options.with_faces;
  tetgen.threads = options.threads;
  if (ext == ".ele" || ext == ".node" || ext == ".face") return read_tetgen_mesh(path, tetgen);
  for (const auto& format : tet_formats())
    if (ext == format.extension) return format.read_file(path, fields);
  // "X.1" is a TetGen basename: its extension is a number, or there is none.
  if (is_file(path + ".ele") || is_file(path + ".node")) return read_tetgen_mesh(path, tetgen);
  if (!is_file(path)) throw core::InputError("no such file (nor " + path + ".ele)", {path});
  throw core::InputError("unknown tet mesh format '" + ext + "' (expected .ele/.node, .vtk, .vtu, .inp)", {path});
}

core::SurfaceMesh read_surface(const std::string& path) {
  const std::string ext = extension_of(path);
  if (path == "-" || ext == ".ply") return read_ply_file(path);
  if (!is_file(path)) throw core::InputError("no such file", {path});
  throw core::InputError("unknown surface format '" + ext + "' (expected .ply)", {path});
}

void write_surface(const core::SurfaceMesh& mesh, const std::string& path, const SurfaceWriteOptions& options) {
  const std::string ext = extension_of(path);
  if (ext == ".vtk") {
    write_vtk_polydata_file(mesh, path, {!options.is_ascii, options.provenance});
    return;
  }
  if (path != "-" && ext != ".ply")
    throw core::UsageError("unknown surface format '" + ext + "' for output (expected .ply or .vtk)", {path});
  PlyWriteOptions ply;
  ply.is_ascii = options.is_ascii;
  ply.provenance = options.provenance;
  write_ply_file(mesh, path, ply);
}

bool is_tet_mesh_path(const std::string& path) {
  const std::string ext = extension_of(path);
  for (const auto& format : tet_formats())
    if (ext == format.extension) return true;
  return false;
}

}  // namespace formats
