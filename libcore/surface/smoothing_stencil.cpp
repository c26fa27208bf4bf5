#include "libcore/surface/smoothing_stencil.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "libcore/errors.h"
#include "libcore/util/parallel_for.h"

namespace core {
namespace {

// The kind of an edge as VTK sees it from one face, or `skipped` when that face is not the one to
// handle it. Values match VTK's vertex types so that the state machine below reads like VTK's.
enum EdgeKind : signed char { skipped = -1, simple_edge = 0, feature_edge = 2, boundary_edge = 3 };

// vtkPolygon::ComputeNormal, which for a triangle is vtkTriangle::ComputeNormal: the cross product
// (c - b) x (a - b), normalised (a zero vector stays zero). Kept operation for operation: on
// marching-cubes surfaces many face pairs meet at exactly 45 or 60 degrees, where the rounding of
// the normals can decide whether an edge is a feature edge.
Vec3 face_normal(const SurfaceMesh& mesh, int face) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(face)];
  const Vec3 v1 = mesh.points[static_cast<std::size_t>(t[0])];
  const Vec3 v2 = mesh.points[static_cast<std::size_t>(t[1])];
  const Vec3 v3 = mesh.points[static_cast<std::size_t>(t[2])];
  const double ax = v3.x - v2.x, ay = v3.y - v2.y, az = v3.z - v2.z;
  const double bx = v1.x - v2.x, by = v1.y - v2.y, bz = v1.z - v2.z;
  Vec3 n{ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx};
  const double length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (length != 0.0) n = Vec3{n.x / length, n.y / length, n.z / length};
  return n;
}

// vtkMath::Normalize: divides by the norm unless it is zero.
Vec3 normalized(Vec3 v) {
  const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return length != 0.0 ? Vec3{v.x / length, v.y / length, v.z / length} : v;
}

// vtkMath::RadiansFromDegrees multiplies by this constant; dividing by 180 could round differently.
double cos_degrees(double degrees) { return std::cos(degrees * 0.017453292519943295); }

// VTK's cell links: the faces around each vertex, ascending, a face listed once per occurrence of
// the vertex in it (as vtkPolyData::BuildLinks does).
struct CellLinks {
  std::vector<int> offsets;  // vertex v: faces[offsets[v] .. offsets[v + 1])
  std::vector<int> faces;

  explicit CellLinks(const SurfaceMesh& mesh) : offsets(mesh.points.size() + 1, 0), faces(3 * mesh.triangles.size()) {
    for (const auto& t : mesh.triangles)
      for (const int v : t) {
        if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
          throw InputError("a face refers to vertex " + std::to_string(v) + " of " + std::to_string(mesh.points.size()));
        ++offsets[static_cast<std::size_t>(v) + 1];
      }
    for (std::size_t v = 1; v < offsets.size(); ++v) offsets[v] += offsets[v - 1];
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      for (const int v : mesh.triangles[f]) faces[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(f);
  }
  const int* begin(int v) const { return faces.data() + offsets[static_cast<std::size_t>(v)]; }
  const int* end(int v) const { return faces.data() + offsets[static_cast<std::size_t>(v) + 1]; }
};

bool contains(const std::array<int, 3>& t, int v) { return t[0] == v || t[1] == v || t[2] == v; }

// What VTK decides for the edge from corner i of face c: GetCellEdgeNeighbors keeps the faces in the
// first vertex's links, other than c, that contain the second vertex (so a face with a repeated vertex
// counts once per occurrence of the first one).
EdgeKind edge_kind(const SurfaceMesh& mesh, const CellLinks& links, int c, int i, const StencilOptions& options,
                   double cos_feature) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(c)];
  const int p1 = t[static_cast<std::size_t>(i)], p2 = t[static_cast<std::size_t>((i + 1) % 3)];
  int count = 0, first = -1;
  bool has_lower = false;
  for (const int* d = links.begin(p1); d != links.end(p1); ++d) {
    if (*d == c || !contains(mesh.triangles[static_cast<std::size_t>(*d)], p2)) continue;
    ++count;
    if (first < 0) first = *d;
    has_lower = has_lower || *d < c;
  }
  if (count == 0) return boundary_edge;
  if (count >= 2) return has_lower ? simple_edge : feature_edge;  // non-manifold: VTK never skips these
  if (first < c) return skipped;                                  // handled from the lower face
  if (options.feature_edge_smoothing && dot(face_normal(mesh, c), face_normal(mesh, first)) <= cos_feature)
    return feature_edge;
  return simple_edge;
}

}  // namespace

std::size_t SmoothingStencil::count(VertexKind k) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

std::size_t SmoothingStencil::count_isolated() const {
  std::size_t n = 0;
  for (std::size_t v = 0; v < kind.size(); ++v) n += offsets[v + 1] == offsets[v];
  return n;
}

SmoothingStencil smoothing_stencil(const SurfaceMesh& mesh, const StencilOptions& options, int threads) {
  const std::size_t n_vertices = mesh.points.size();
  const std::size_t n_faces = mesh.triangles.size();
  const double cos_feature = cos_degrees(options.feature_angle);
  const double cos_edge = cos_degrees(options.edge_angle);
  const CellLinks links(mesh);

  // Edge kinds depend on topology and normals only, so they are decided first, per half-edge, each
  // independently of the others (so in parallel, without changing anything).
  SmoothingStencil stencil;
  std::vector<signed char> kinds(3 * n_faces);
  parallel_for(n_faces, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
      for (int i = 0; i < 3; ++i)
        kinds[3 * c + static_cast<std::size_t>(i)] = edge_kind(mesh, links, static_cast<int>(c), i, options, cos_feature);
  });
  std::size_t events = 0;
  for (std::size_t h = 0; h < kinds.size(); ++h) {
    const signed char k = kinds[h];
    if (k == skipped) continue;
    events += 2;
    const auto& t = mesh.triangles[h / 3];
    const int p1 = t[h % 3], p2 = t[(h + 1) % 3];
    if (p1 == p2) continue;  // not an edge
    stencil.boundary_edges += k == boundary_edge;
    // A non-manifold edge is handled from every face on it; it is a feature edge at the lowest.
    if (k == feature_edge) {
      int faces_on_edge = 0;
      for (const int* d = links.begin(p1); d != links.end(p1); ++d)
        faces_on_edge += contains(mesh.triangles[static_cast<std::size_t>(*d)], p2);
      stencil.non_manifold_edges += faces_on_edge > 2;
    }
  }

  // Then VTK's per-vertex state machine over the edge events of each vertex, in VTK's order: faces
  // ascending, corners in order, an edge's first vertex before its second. The first
  // feature/boundary edge resets the list to that edge's other end; after it only feature/boundary
  // edges are added, and a boundary edge makes the vertex a boundary vertex.
  stencil.kind.assign(n_vertices, VertexKind::simple);
  stencil.offsets.assign(n_vertices + 1, 0);
  stencil.neighbours.reserve(events);
  for (std::size_t v = 0; v < n_vertices; ++v) {
    const int vertex = static_cast<int>(v);
    const std::size_t begin = stencil.neighbours.size();
    VertexKind type = VertexKind::simple;
    auto on_edge = [&](int other, signed char edge) {
      if (edge != simple_edge && type == VertexKind::simple) {
        stencil.neighbours.resize(begin);
        stencil.neighbours.push_back(other);
        type = edge == boundary_edge ? VertexKind::boundary_edge : VertexKind::feature_edge;
      } else if ((edge != simple_edge && type != VertexKind::fixed) || (edge == simple_edge && type == VertexKind::simple)) {
        stencil.neighbours.push_back(other);
        if (type != VertexKind::simple && edge == boundary_edge) type = VertexKind::boundary_edge;
      }
    };
    int previous = -1;
    for (const int* d = links.begin(vertex); d != links.end(vertex); ++d) {
      if (*d == previous) continue;  // a face with a repeated vertex is linked twice, walked once
      previous = *d;
      const auto& t = mesh.triangles[static_cast<std::size_t>(*d)];
      for (std::size_t i = 0; i < 3; ++i) {
        const signed char edge = kinds[3 * static_cast<std::size_t>(*d) + i];
        if (edge == skipped) continue;
        const int p1 = t[i], p2 = t[(i + 1) % 3];
        if (p1 == vertex) on_edge(p2, edge);
        if (p2 == vertex) on_edge(p1, edge);
      }
    }
    // Post-processing: a vertex on feature/boundary edges moves only along exactly two of them, when
    // they do not turn by more than the edge angle at it (measured on the input).
    if (type == VertexKind::feature_edge || type == VertexKind::boundary_edge) {
      const std::size_t n = stencil.neighbours.size() - begin;
      if (!options.boundary_smoothing && type == VertexKind::boundary_edge) {
        type = VertexKind::fixed;
      } else if (n != 2) {
        type = VertexKind::fixed;
      } else {
        const Vec3 x1 = mesh.points[static_cast<std::size_t>(stencil.neighbours[begin])];
        const Vec3 x2 = mesh.points[v];
        const Vec3 x3 = mesh.points[static_cast<std::size_t>(stencil.neighbours[begin + 1])];
        if (dot(normalized(x2 - x1), normalized(x3 - x2)) < cos_edge) type = VertexKind::fixed;
      }
    }
    stencil.kind[v] = type;
    stencil.offsets[v + 1] = stencil.neighbours.size();
  }
  return stencil;
}

}  // namespace core
