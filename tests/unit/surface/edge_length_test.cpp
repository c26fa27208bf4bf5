// mean_edge_length on hand-built surfaces with exact lengths.
#include "libcore/surface/edge_length.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(MeanEdgeLength, RightTriangleIsTheMeanOfItsThreeSides) {
  core::SurfaceMesh mesh;
  mesh.points = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_DOUBLE_EQ(core::mean_edge_length(mesh), (3.0 + 4.0 + 5.0) / 3.0);
}

TEST(MeanEdgeLength, SharedEdgesCountOncePerTriangle) {
  // A unit square split along its diagonal: sides 1, 1, 1, 1 and the diagonal twice.
  core::SurfaceMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_DOUBLE_EQ(core::mean_edge_length(mesh), (4.0 + 2.0 * std::sqrt(2.0)) / 6.0);
}

TEST(MeanEdgeLength, PointsWithoutTrianglesHaveNoEdges) {
  core::SurfaceMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(core::mean_edge_length(mesh), 0.0);
}

}  // namespace
