#include "libcore/surface/vdb_mesher.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <string>

#include "libcore/errors.h"
#include "libcore/volume/vdb_access.h"

namespace core {

namespace {

// A float grid with the same topology as `source` whose values are value_of(source value): the
// label's 0/1 indicator, or the labels as numbers.
template <class ValueOf>
openvdb::FloatGrid::Ptr float_field(const openvdb::Int32Grid& source, ValueOf value_of) {
  auto field = openvdb::FloatGrid::create(0.0f);
  field->setTransform(source.transform().copy());
  field->tree().topologyUnion(source.tree());
  openvdb::tree::LeafManager<openvdb::FloatTree> leaves(field->tree());
  leaves.foreach ([&](openvdb::FloatTree::LeafNodeType& leaf, std::size_t) {
    const auto* from = source.tree().probeConstLeaf(leaf.origin());
    for (openvdb::Index n = 0; n < openvdb::FloatTree::LeafNodeType::SIZE; ++n)
      leaf.setValueOnly(n, from ? value_of(from->getValue(n)) : 0.0f);
  });
  auto tile = field->tree().beginValueOn();
  tile.setMaxDepth(openvdb::FloatTree::ValueOnIter::LEAF_DEPTH - 1);
  const auto reader = source.getConstAccessor();
  for (; tile; ++tile) tile.setValue(value_of(reader.getValue(tile.getCoord())));
  return field;
}

double determinant(const GridGeometry& g) {
  const auto& d = g.direction;
  return (d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
          d[2] * (d[3] * d[7] - d[4] * d[6])) *
         g.spacing[0] * g.spacing[1] * g.spacing[2];
}

double squared_distance(const openvdb::Vec3s& a, const openvdb::Vec3s& b) {
  return static_cast<double>((a - b).lengthSqr());
}

}  // namespace

SurfaceMesh vdb_isosurface(const Volume& volume, const IsoSurfaceParams& params, const VdbMesherParams& mesher) {
  IsoSurfaceParams checked = params;
  checked.pad = true;
  check_iso_params(volume, checked);
  if (!params.label && params.iso <= 0)
    throw UsageError("--method vdb needs the background 0 outside the surface (iso > 0), got iso " +
                     std::to_string(params.iso));
  ensure_openvdb();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(std::max(1, params.threads)));

  // The field whose `iso` level is the surface; values above it are inside (OpenVDB's fog convention).
  openvdb::FloatGrid::Ptr field;
  const auto grid = VdbAccess::grid(volume);
  if (volume.kind() == VolumeKind::labels) {
    const auto labels = openvdb::gridConstPtrCast<openvdb::Int32Grid>(grid);
    if (params.label) {
      const std::int32_t label = *params.label;
      field = float_field(*labels, [label](std::int32_t v) { return v == label ? 1.0f : 0.0f; });
    } else {
      field = float_field(*labels, [](std::int32_t v) { return static_cast<float>(v); });
    }
  } else {
    const auto image = VdbAccess::float_image(volume);  // an integer image: a float copy
    if (params.label) {
      const float label = static_cast<float>(*params.label);
      field = image->deepCopy();
      openvdb::tree::LeafManager<openvdb::FloatTree>(field->tree())
          .foreach ([label](openvdb::FloatTree::LeafNodeType& leaf, std::size_t) {
            for (auto v = leaf.beginValueAll(); v; ++v) v.setValue(*v == label ? 1.0f : 0.0f);
          });
      auto tile = field->tree().beginValueAll();
      tile.setMaxDepth(openvdb::FloatTree::ValueAllIter::LEAF_DEPTH - 1);
      for (; tile; ++tile) tile.setValue(*tile == label ? 1.0f : 0.0f);
    } else {
      // A shallow copy: it shares the (only read) tree, so that setting the class below leaves the
      // volume's grid untouched.
      field = std::const_pointer_cast<openvdb::FloatGrid>(image)->copy();
    }
  }
  field->setGridClass(openvdb::GRID_FOG_VOLUME);

  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  try {
    const auto level_set = openvdb::tools::levelSetRebuild(*field, static_cast<float>(params.iso), 3.0f, 3.0f);
    openvdb::tools::volumeToMesh(*level_set, points, triangles, quads, 0.0, std::clamp(mesher.adaptivity, 0.0, 1.0));
  } catch (const openvdb::Exception& e) {
    throw ProcessingError(std::string("OpenVDB could not mesh the volume: ") + e.what());
  }

  SurfaceMesh mesh;
  mesh.points.reserve(points.size());
  for (const auto& p : points) mesh.points.push_back({double(p.x()), double(p.y()), double(p.z())});
  // OpenVDB's polygons of a level set run clockwise seen from outside (index space); ours run
  // counter-clockwise, in world space.
  const bool is_flipped = determinant(volume.geometry()) > 0;
  auto add = [&](int a, int b, int c) {
    mesh.triangles.push_back(is_flipped ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c});
  };
  for (const auto& t : triangles) add(int(t[0]), int(t[1]), int(t[2]));
  for (const auto& q : quads) {
    const int a = int(q[0]), b = int(q[1]), c = int(q[2]), d = int(q[3]);
    if (squared_distance(points[q[0]], points[q[2]]) <= squared_distance(points[q[1]], points[q[3]])) {
      add(a, b, c);
      add(a, c, d);
    } else {
      add(a, b, d);
      add(b, c, d);
    }
  }
  return mesh;
}

}  // namespace core
