// Filling cavities: a closed shell is filled exactly, an opened one is not, a cavity open through the
// volume's border is not, and a leak through an edge only counts with 18- or 26-connectivity.
#include "libcore/volume/fill_holes.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "tests/unit/volume/volume_builders.h"

namespace {

// The shell of the box first..last (its faces), hollow inside.
test::VoxelSet shell(test::Voxel first, test::Voxel last) {
  test::VoxelSet s;
  for (const auto& p : test::box_voxels(first, last))
    for (std::size_t a = 0; a < 3; ++a)
      if (p[a] == first[a] || p[a] == last[a]) s.insert(p);
  return s;
}

}  // namespace

TEST(FillHoles, AClosedShellBecomesSolid) {
  core::Volume v = test::mask_volume({9, 9, 9}, shell({1, 1, 1}, {7, 7, 7}));
  const core::FillHolesResult r = core::fill_holes(v, core::Connectivity3D::faces);
  EXPECT_EQ(r.holes, 1u);
  EXPECT_EQ(r.voxels, 5u * 5 * 5);
  EXPECT_EQ(test::voxels_of(v), test::box_voxels({1, 1, 1}, {7, 7, 7}));
}

TEST(FillHoles, TwoCavitiesAreCountedApart) {
  test::VoxelSet s = shell({0, 0, 0}, {4, 4, 4});
  for (const auto& p : shell({6, 0, 0}, {8, 2, 2})) s.insert(p);  // a 1-voxel cavity at (7, 1, 1)
  core::Volume v = test::mask_volume({10, 6, 6}, s);
  const core::FillHolesResult r = core::fill_holes(v, core::Connectivity3D::faces);
  EXPECT_EQ(r.holes, 2u);
  EXPECT_EQ(r.voxels, 27u + 1u);
}

TEST(FillHoles, AnOpenedShellIsNotACavity) {
  test::VoxelSet s = shell({1, 1, 1}, {7, 7, 7});
  s.erase({4, 4, 7});  // a hole in the top face
  core::Volume v = test::mask_volume({9, 9, 9}, s);
  EXPECT_EQ(core::fill_holes(v, core::Connectivity3D::faces).voxels, 0u);
  EXPECT_EQ(test::voxels_of(v), s);
}

TEST(FillHoles, ACavityOpenThroughTheVolumesBorderIsNotFilled) {
  // A shell whose top face is missing, standing on the top of the extent: open to the outside there.
  test::VoxelSet s = shell({1, 1, 1}, {7, 7, 8});
  for (const auto& p : test::box_voxels({2, 2, 8}, {6, 6, 8})) s.erase(p);
  core::Volume v = test::mask_volume({9, 9, 9}, s);
  EXPECT_EQ(core::fill_holes(v, core::Connectivity3D::faces).voxels, 0u);
}

TEST(FillHoles, ALeakThroughAnEdgeDependsOnConnectivity) {
  // The shell of a 3x3x3 cube around a 1-voxel cavity at (2, 2, 2), without its edge voxel (3, 3, 2):
  // the cavity's face neighbours are all inside, but it meets the outside across an edge.
  test::VoxelSet s = shell({1, 1, 1}, {3, 3, 3});
  s.erase({3, 3, 2});
  const test::VoxelSet before = s;
  core::Volume six = test::mask_volume({5, 5, 5}, s);
  EXPECT_EQ(core::fill_holes(six, core::Connectivity3D::faces).voxels, 1u);  // only face steps: closed
  core::Volume eighteen = test::mask_volume({5, 5, 5}, before);
  EXPECT_EQ(core::fill_holes(eighteen, core::Connectivity3D::edges).voxels, 0u);
}

// scipy.ndimage.binary_fill_holes (the background flooded from outside the array, through its
// structure) on pseudo-random masks dense enough to enclose cavities, for 6-, 18- and 26-connectivity.
TEST(FillHoles, MatchesScipyBinaryFillHoles) {
  REQUIRE_PYTHON_MODULE("scipy");
  const std::array<int, 3> size{16, 14, 12};
  test::VoxelSet in;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
        if (test::noise(i, j, k, 31) < 0.62) in.insert({i, j, k});
  test::TempDir dir;
  std::string bytes;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) bytes += in.count({i, j, k}) ? '\1' : '\0';
  test::write_file(dir.file("mask.raw"), bytes);
  for (int c : {6, 18, 26}) {
    core::Volume v = test::mask_volume(size, in);
    const core::FillHolesResult r = core::fill_holes(v, core::connectivity_3d(c));
    const std::string script = "import numpy, scipy.ndimage as nd\n"
                               "m = numpy.fromfile('" + dir.file("mask.raw") + "', dtype=numpy.uint8).reshape(12, 14, 16) > 0\n"
                               "s = nd.generate_binary_structure(3, " + std::to_string(c == 6 ? 1 : c == 18 ? 2 : 3) + ")\n"
                               "f = nd.binary_fill_holes(m, structure=s)\n"
                               "f.astype(numpy.uint8).tofile('" + dir.file("filled.raw") + "')\n";
    ASSERT_TRUE(test::run_python(script));
    const std::string filled = test::read_file(dir.file("filled.raw"));
    ASSERT_EQ(filled.size(), bytes.size());
    test::VoxelSet expected;
    std::size_t n = 0;
    for (int k = 0; k < size[2]; ++k)
      for (int j = 0; j < size[1]; ++j)
        for (int i = 0; i < size[0]; ++i, ++n)
          if (filled[n]) expected.insert({i, j, k});
    EXPECT_EQ(test::voxels_of(v), expected) << c;
    if (c == 6) {
      EXPECT_GT(r.voxels, 0u) << "no cavity: the case tests nothing";
    }
  }
}

TEST(FillHoles, NeedsAMask) {
  core::Volume labels = test::label_volume(test::geometry_of({3, 3, 3}), [](int, int, int) { return 1; });
  EXPECT_THROW(core::fill_holes(labels, core::Connectivity3D::faces), core::UsageError);
}
