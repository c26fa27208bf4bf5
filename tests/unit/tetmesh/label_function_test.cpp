// vol2tet's labelling function with voxel strengths: the codes on hand-built shapes, the vote at
// hand-computed points, and the volume the function encloses (sampled finely) against the voxels'.

#include "libcore/tetmesh/label_stages/label_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace {

using core::detail::LabelBlock;

// A block of n^3 unit voxels, label 1 where `inside(i, j, k)`.
LabelBlock block_of(int n, const std::function<bool(int, int, int)>& inside) {
  LabelBlock b;
  b.size = {n, n, n};
  b.subdomain.assign(static_cast<std::size_t>(n * n * n), 0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (inside(i, j, k)) b.subdomain[static_cast<std::size_t>(i + n * (j + n * k))] = 1;
  return b;
}

std::uint8_t code_at(const LabelBlock& b, const std::vector<std::uint8_t>& codes, int i, int j, int k) {
  return codes[static_cast<std::size_t>(i + b.size[0] * (j + b.size[1] * k))];
}

// Volume where subdomain_at gives label 1, sampled s^3 per cell between voxel centres; a cell whose
// 8 voxels all have one label is that label throughout (each vote is then that label's).
double enclosed_volume(const LabelBlock& b, int s) {
  double volume = 0;
  const double step = 1.0 / s;
  const auto label = [&b](int i, int j, int k) {
    return b.subdomain[static_cast<std::size_t>(i + b.size[0] * (j + b.size[1] * k))];
  };
  for (int k = 0; k + 1 < b.size[2]; ++k)
    for (int j = 0; j + 1 < b.size[1]; ++j)
      for (int i = 0; i + 1 < b.size[0]; ++i) {
        bool is_uniform = true;
        for (int c = 1; c < 8; ++c)
          is_uniform = is_uniform && label(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2)) == label(i, j, k);
        if (is_uniform) {
          volume += label(i, j, k) == 1;
          continue;
        }
        for (int w = 0; w < s; ++w)
          for (int v = 0; v < s; ++v)
            for (int u = 0; u < s; ++u)
              if (core::detail::subdomain_at(b, {i + (u + 0.5) * step, j + (v + 0.5) * step, k + (w + 0.5) * step}) ==
                  1)
                volume += step * step * step;
      }
  return volume;
}

double voxels_of(const LabelBlock& b) {
  double n = 0;
  for (const auto v : b.subdomain) n += v == 1;
  return n;
}

TEST(VoxelStrengths, CountConvexEdgesOfThinParts) {
  // a 1x1x4 rod along z, a 2x2x2 cube and a 3x3x3 cube apart
  const auto b = block_of(14, [](int i, int j, int k) {
    const bool rod = i == 2 && j == 2 && k >= 2 && k < 6;
    const bool small_cube = i >= 2 && i < 4 && j >= 9 && j < 11 && k >= 2 && k < 4;
    const bool cube = i >= 7 && i < 10 && j >= 7 && j < 10 && k >= 7 && k < 10;
    return rod || small_cube || cube;
  });
  const auto codes = core::label_stages::voxel_strengths(b, 0);
  EXPECT_EQ(code_at(b, codes, 2, 2, 3), 4);  // inside the rod: two axes with two foreign neighbours
  EXPECT_EQ(code_at(b, codes, 2, 2, 2), 8);  // its end: 2x2 + 2x1 + 1x2
  EXPECT_EQ(code_at(b, codes, 2, 9, 2), 3);  // the small cube's corner: 1x1 three times
  EXPECT_EQ(code_at(b, codes, 2, 1, 3), 0);  // background beside the rod: one foreign neighbour
  EXPECT_EQ(code_at(b, codes, 0, 0, 0), 0);  // the outer layer
  // The 3x3x3 cube has an interior voxel: a thick part, whose convex and concave edges cancel on
  // the whole, is left as it is.
  EXPECT_EQ(code_at(b, codes, 7, 7, 7), 0);
  EXPECT_EQ(code_at(b, codes, 8, 7, 7), 0);
  const auto lone = block_of(3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });
  EXPECT_EQ(core::label_stages::voxel_strengths(lone, 0)[13], 12);
  // A one-voxel crevice in the background's side is thin too: 2x2 in the slit's plane.
  const auto slit = block_of(9, [](int i, int, int) { return i != 4; });
  EXPECT_EQ(code_at(slit, core::label_stages::voxel_strengths(slit, 0), 4, 4, 4), 0);  // a sheet: exact as it is
}

TEST(VoxelStrengths, StrongerVoxelWinsFartherOut) {
  auto b = block_of(3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });
  // At 0.65 voxel from the lone voxel along x: trilinear votes 0.35 against 0.65, the background's;
  // with the lone voxel's strength 2.4, 0.84 against 0.65.
  EXPECT_EQ(core::detail::subdomain_at(b, {1.65, 1, 1}), 0);
  b.strength = core::label_stages::voxel_strengths(b, 0);
  EXPECT_DOUBLE_EQ(core::detail::strength_of(12), 2.4);
  EXPECT_EQ(core::detail::subdomain_at(b, {1.65, 1, 1}), 1);
  EXPECT_EQ(core::detail::subdomain_at(b, {1.72, 1, 1}), 0);  // 0.28 x 2.4 = 0.672 against 0.72
}

TEST(VoxelStrengths, FlatFacesStayOnTheVoxelFaces) {
  auto b = block_of(6, [](int i, int, int) { return i <= 2; });
  b.strength = core::label_stages::voxel_strengths(b, 0);
  for (const double y : {1.0, 1.3, 2.5})
    for (const double z : {1.0, 2.2}) {
      EXPECT_EQ(core::detail::subdomain_at(b, {2.49, y, z}), 1);
      EXPECT_EQ(core::detail::subdomain_at(b, {2.51, y, z}), 0);
    }
}

TEST(VoxelStrengths, OnlyLabelsMadeOfThinParts) {
  // label 1: a 1x1 rod of 6 voxels (all thin); label 2: a 3x3x3 cube (none thin: each has the
  // cube's centre around it) with a 1x1 rod of 4 on one face (thin but where it meets the face, whose
  // centre it makes interior: 3 of 31 voxels, 0.097).
  LabelBlock b = block_of(14, [](int i, int j, int k) { return i == 2 && j == 2 && k >= 2 && k < 8; });
  const auto set = [&b](int i, int j, int k) { b.subdomain[static_cast<std::size_t>(i + 14 * (j + 14 * k))] = 2; };
  for (int k = 5; k < 8; ++k)
    for (int j = 5; j < 8; ++j)
      for (int i = 5; i < 8; ++i) set(i, j, k);
  for (int i = 8; i < 12; ++i) set(i, 6, 6);
  const auto all = core::label_stages::voxel_strengths(b, 0);
  EXPECT_EQ(code_at(b, all, 2, 2, 4), 4);
  EXPECT_EQ(code_at(b, all, 5, 5, 5), 0);  // the cube's corner is not thin
  EXPECT_EQ(code_at(b, all, 8, 6, 6), 0);  // the fin, where it meets the cube
  EXPECT_EQ(code_at(b, all, 9, 6, 6), 4);
  EXPECT_EQ(code_at(b, all, 11, 6, 6), 8);  // its end
  const auto some = core::label_stages::voxel_strengths(b, 0.15);
  EXPECT_EQ(code_at(b, some, 2, 2, 4), 4);
  EXPECT_EQ(code_at(b, some, 11, 6, 6), 0);  // 0.097 of label 2 is thin
  EXPECT_EQ(code_at(b, core::label_stages::voxel_strengths(b, 0.09), 11, 6, 6), 8);
}

TEST(VoxelStrengths, GainScalesTheExcess) {
  EXPECT_DOUBLE_EQ(core::detail::strength_of(4), 1.63);
  EXPECT_DOUBLE_EQ(core::detail::strength_of(4, 2), 2.26);
  EXPECT_DOUBLE_EQ(core::detail::strength_of(0, 2), 1);
  // a longer reach with gain 2: the lone voxel's 0.28 x 3.8 = 1.064 against 0.72
  auto b = block_of(3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });
  b.strength = core::label_stages::voxel_strengths(b, 0);
  b.strength_gain = 2;
  EXPECT_EQ(core::detail::subdomain_at(b, {1.72, 1, 1}), 1);
}

// Background volume (subdomain_at 0) in the box [lo, hi] of voxel centres, sampled s^3 per voxel.
double open_volume(const LabelBlock& b, const double lo[3], const double hi[3], int s) {
  double volume = 0;
  const double step = 1.0 / s;
  for (double z = lo[2] + step / 2; z < hi[2]; z += step)
    for (double y = lo[1] + step / 2; y < hi[1]; y += step)
      for (double x = lo[0] + step / 2; x < hi[0]; x += step)
        if (core::detail::subdomain_at(b, {x, y, z}) == 0) volume += step * step * step;
  return volume;
}

TEST(VoxelStrengths, CrevicesBetweenThinWallsStayOpen) {
  // A ring of one-voxel walls (x, y 3..5 but the centre) two voxels tall (z 3..4) on a one-voxel
  // floor (4, 4, 2): a pit one voxel wide and two deep, open at the top. The walls' lower voxels have
  // a convex edge each (background below them), so they are strengthened and push into the pit.
  const auto b0 = block_of(9, [](int i, int j, int k) {
    if (k == 2) return i == 4 && j == 4;
    return k >= 3 && k <= 4 && i >= 3 && i <= 5 && j >= 3 && j <= 5 && !(i == 4 && j == 4);
  });
  const auto with = core::label_stages::voxel_strengths(b0, 0);
  const auto without = core::label_stages::voxel_strengths(b0, 0, false);
  EXPECT_EQ(code_at(b0, with, 3, 4, 3), 2);                              // a wall's lower voxel: 2x1
  EXPECT_EQ(code_at(b0, with, 3, 4, 3), code_at(b0, without, 3, 4, 3));  // the walls keep theirs
  EXPECT_EQ(code_at(b0, without, 4, 4, 3), 0);
  EXPECT_EQ(code_at(b0, with, 4, 4, 3), 8);  // the pit's bottom: 2x2 + 2x1 + 1x2
  // The pit's background within its voxels (x, y 3.5..4.5, z 2.5..4.5: 2 voxels).
  const double lo[3] = {3.5, 3.5, 2.5}, hi[3] = {4.5, 4.5, 4.5};
  auto plain = b0, strong = b0, open = b0;
  strong.strength = without;
  open.strength = with;
  const double v_plain = open_volume(plain, lo, hi, 16), v_strong = open_volume(strong, lo, hi, 16),
               v_open = open_volume(open, lo, hi, 16);
  EXPECT_LT(v_strong, v_plain) << "the walls' strengths narrow the pit";
  EXPECT_GT(v_open, v_strong) << "plain " << v_plain << ", strong " << v_strong;
}

TEST(VoxelStrengths, PitsInThinWallsStayOpen) {
  // A sheet two voxels thick (z 3..4, x and y 2..8) with a one-voxel pit in its top layer at
  // (5, 5, 4), open to the background above, which is not thin there (the frog's nerve alone missed
  // such a pit by 1.03 mm). The pit's walls have a convex edge each, so they are strengthened.
  const auto b0 = block_of(11, [](int i, int j, int k) {
    return k >= 3 && k <= 4 && i >= 2 && i <= 8 && j >= 2 && j <= 8 && !(i == 5 && j == 5 && k == 4);
  });
  const auto codes = core::label_stages::voxel_strengths(b0, 0);
  EXPECT_EQ(code_at(b0, codes, 4, 5, 4), 1);  // a wall: 1x1
  EXPECT_EQ(code_at(b0, codes, 5, 5, 4), 8);  // the pit: 2x2 + 2x1 + 1x2
  EXPECT_EQ(code_at(b0, codes, 5, 5, 5), 0);  // open background above it
  EXPECT_EQ(code_at(b0, codes, 3, 3, 5), 0);  // above the flat top
  // The pit's background within its voxel (x, y 4.5..5.5, z 3.5..4.5), against the same walls with
  // the pit left without a strength.
  auto shut = b0, open = b0;
  open.strength = codes;
  shut.strength = codes;
  shut.strength[static_cast<std::size_t>(5 + 11 * (5 + 11 * 4))] = 0;
  const double lo[3] = {4.5, 4.5, 3.5}, hi[3] = {5.5, 5.5, 4.5};
  const double v_plain = open_volume(b0, lo, hi, 16), v_shut = open_volume(shut, lo, hi, 16),
               v_open = open_volume(open, lo, hi, 16);
  EXPECT_LT(v_shut, v_plain) << "the walls' strengths narrow the pit";
  EXPECT_GT(v_open, v_plain) << "shut " << v_shut;
}

struct Shape {
  const char* name;
  int n;
  std::function<bool(int, int, int)> inside;
};

TEST(VoxelStrengths, EnclosedVolumeIsTheVoxels) {
  const std::vector<Shape> shapes = {
      {"lone voxel", 5, [](int i, int j, int k) { return i == 2 && j == 2 && k == 2; }},
      {"1x1 rod", 10, [](int i, int j, int k) { return i == 4 && j == 4 && k >= 1 && k < 9; }},
      {"2x2 rod", 10, [](int i, int j, int k) { return i >= 4 && i < 6 && j >= 4 && j < 6 && k >= 1 && k < 9; }},
      {"2x2x2 cube", 6, [](int i, int j, int k) { return i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4; }},
      {"one-voxel sheet", 9, [](int i, int j, int k) { return i >= 1 && i < 8 && j >= 1 && j < 8 && k == 4; }},
      {"1x2 bar", 9, [](int i, int j, int k) { return i == 4 && j >= 4 && j < 6 && k >= 1 && k < 8; }},
      {"L of 1x1 rods", 9,
       [](int i, int j, int k) { return k == 4 && ((i == 2 && j >= 2 && j < 7) || (j == 2 && i >= 2 && i < 7)); }},
  };
  for (const Shape& shape : shapes) {
    auto b = block_of(shape.n, shape.inside);
    const double voxels = voxels_of(b);
    const double plain = enclosed_volume(b, 16);
    b.strength = core::label_stages::voxel_strengths(b, 0);
    const double kept = enclosed_volume(b, 16);
    EXPECT_NEAR(kept / voxels, 1.0, 0.025) << shape.name << ": plain " << plain / voxels;
    EXPECT_GE(std::abs(plain / voxels - 1), std::abs(kept / voxels - 1)) << shape.name;
  }
  // A thick part keeps the plain function.
  auto ball =
      block_of(11, [](int i, int j, int k) { return (i - 5) * (i - 5) + (j - 5) * (j - 5) + (k - 5) * (k - 5) <= 10; });
  const double plain = enclosed_volume(ball, 8);
  ball.strength = core::label_stages::voxel_strengths(ball, 0);
  EXPECT_EQ(enclosed_volume(ball, 8), plain);
  // the 0.5 level of plain trilinear indicators: a one-voxel rod keeps about 61% of its section
  auto rod = block_of(10, [](int i, int j, int k) { return i == 4 && j == 4 && k >= 0 && k < 10; });
  EXPECT_NEAR(enclosed_volume(rod, 20) / 9.0, 4 * (0.5 - 0.5 * std::log(2.0)), 0.01);
}

}  // namespace
