// volseg's steps: parsing each option's value, and applying steps in order (order matters).
#include "libcore/volume/segmentation.h"

#include <gtest/gtest.h>

#include "libcore/errors.h"
#include "libcore/volume/dense_block.h"
#include "tests/unit/volume/volume_builders.h"

TEST(SegmentationSteps, ParseValues) {
  EXPECT_EQ(core::parse_step("label", "1,14").labels, (std::vector<std::int32_t>{1, 14}));
  const auto g = core::parse_step("gaussian", "2,1");
  EXPECT_EQ(g.sigma, 2);
  EXPECT_EQ(g.radius_factor, 1);
  EXPECT_EQ(core::parse_step("gaussian", "1.5").radius_factor, 1.5);  // VTK's default factor
  EXPECT_EQ(core::parse_step("shrink", "3").factors, (std::array<int, 3>{3, 3, 3}));
  EXPECT_EQ(core::parse_step("shrink", "1,2,3").factors, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(core::parse_step("islands-2d", "4").count, 4);
  EXPECT_EQ(core::parse_step("resample", "0.5").spacing, 0.5);
  EXPECT_EQ(core::parse_step("threshold", "100:200").range.high, 200);
  EXPECT_EQ(core::parse_step("keep-largest", "").kind, core::StepKind::keep_largest);
  EXPECT_FALSE(core::step_kind_of("connectivity"));
  const std::pair<const char*, const char*> bad[] = {
      {"gaussian", "0"},      {"gaussian", "-1"},    {"gaussian", "2,0"},    {"gaussian", "1,2,3"}, {"gaussian", "x"},
      {"shrink", "0"},        {"shrink", "2,2"},     {"shrink", "2.5"},      {"islands-2d", "0"},   {"islands-2d", "4.5"},
      {"min-component", "-3"}, {"close", "0"},       {"open", "r"},          {"resample", "0"},     {"resample", "inf"},
      {"label", ""},          {"threshold", "5:1"}};
  for (const auto& [option, value] : bad) {
    try {
      core::parse_step(option, value);
      ADD_FAILURE() << option << " " << value << " was accepted";
    } catch (const core::UsageError& error) {
      EXPECT_NE(std::string(error.what()).find(std::string("--") + option), std::string::npos) << error.what();
    }
  }
}

TEST(SegmentationSteps, OrderMatters) {
  // A labels volume: label 1 in a 4x4x4 block, label 2 next to it. --label 1 then --gaussian blurs the
  // mask of label 1; --gaussian first refuses (labels cannot be blurred), and --threshold after a
  // blur of a mask selects fewer voxels than before it.
  const core::Volume labels = test::label_volume(test::geometry_of({12, 8, 8}), [](int i, int j, int k) {
    const bool block = i >= 2 && i <= 5 && j >= 2 && j <= 5 && k >= 2 && k <= 5;
    return block ? 1 : (i >= 7 && i <= 9 && j >= 2 && j <= 4 && k >= 2 && k <= 4 ? 2 : 0);
  });
  const core::SegmentationSettings settings;
  core::Volume a = labels;
  for (const auto& [o, v] : std::vector<std::pair<std::string, std::string>>{{"label", "1"}, {"gaussian", "1,2"}})
    core::apply_step(a, core::parse_step(o, v), settings);
  EXPECT_GT(a.stored_voxels(), 64u);
  core::Volume b = labels;
  EXPECT_THROW(core::apply_step(b, core::parse_step("gaussian", "1,2"), settings), core::UsageError);

  core::Volume c = labels;
  core::apply_step(c, core::parse_step("label", "1,2"), settings);
  core::apply_step(c, core::parse_step("gaussian", "1,2"), settings);
  const auto facts = core::apply_step(c, core::parse_step("threshold", "127.5:"), settings);
  core::Volume d = labels;
  core::apply_step(d, core::parse_step("label", "1,2"), settings);
  const auto before = core::apply_step(d, core::parse_step("threshold", "127.5:"), settings);
  EXPECT_EQ(before.at("selected"), 64 + 27);
  EXPECT_LT(facts.at("selected").get<std::size_t>(), 64u + 27u);  // the blur rounds the corners off
}

TEST(SegmentationSteps, FactsOfEachStep) {
  const core::Volume labels = test::label_volume(test::geometry_of({10, 10, 3}), [](int i, int j, int) {
    if (i == 8 && j == 8) return 3;  // a 1-voxel speck per slice
    return i >= 1 && i <= 5 && j >= 1 && j <= 5 && !(i == 3 && j == 3) ? 3 : 0;  // a square with a pinhole
  });
  core::SegmentationSettings settings;
  core::Volume v = labels;
  auto facts = core::apply_step(v, core::parse_step("label", "3"), settings);
  EXPECT_EQ(facts.at("selected"), 3 * (24 + 1));
  EXPECT_EQ(facts.at("voxels_in"), 3 * (24 + 1));
  facts = core::apply_step(v, core::parse_step("islands-2d", "2"), settings);
  EXPECT_EQ(facts.at("islands_removed"), 3);
  EXPECT_EQ(facts.at("holes_filled"), 3);
  EXPECT_EQ(facts.at("voxels_out"), 3 * 25);
  EXPECT_EQ(core::step_summary(core::parse_step("islands-2d", "2"), facts),
            "3 islands (3 voxels) removed, 3 holes (3 voxels) filled");
  facts = core::apply_step(v, core::parse_step("keep-largest", ""), settings);
  EXPECT_EQ(facts.at("components"), 1);
  EXPECT_EQ(facts.at("removed_voxels"), 0);
  // One pass on a chosen value, on the labels volume itself.
  core::Volume w = labels;
  settings.island_value = 3;
  settings.replace_value = 7;
  facts = core::apply_step(w, core::parse_step("islands-2d", "2"), settings);
  EXPECT_EQ(facts.at("islands_replaced"), 3);
  EXPECT_EQ(w.value(8, 8, 1), 7);
  EXPECT_EQ(w.value(3, 3, 1), 0);  // holes of 0 are not touched in this mode
  settings.island_value.reset();
  EXPECT_THROW(core::apply_step(w, core::parse_step("islands-2d", "2"), settings), core::UsageError);
}

TEST(DenseBlock, BoxesBeyondTheExtentReadAsBackground) {
  const core::Volume v = test::mask_volume({4, 3, 2}, {{0, 0, 0}, {3, 2, 1}});
  EXPECT_EQ(core::stored_bounds(v), (core::IndexBox{{0, 0, 0}, {3, 2, 1}}));
  const core::IndexBox box = core::stored_bounds(v).grown(1);
  const auto block = core::read_image_block(v, box);
  EXPECT_EQ(block.values.size(), 6u * 5 * 4);
  EXPECT_EQ(block.values[block.at(0, 0, 0)], 255.0f);
  EXPECT_EQ(block.values[block.at(-1, -1, -1)], 0.0f);
  EXPECT_EQ(block.values[block.at(3, 2, 1)], 255.0f);
  // Back to a volume: only the extent is kept.
  auto changed = block;
  changed.values[changed.at(-1, 0, 0)] = 255.0f;  // outside: dropped
  changed.values[changed.at(1, 1, 1)] = 255.0f;
  const core::Volume back = core::image_from_block(changed, v.geometry(), v.metadata());
  EXPECT_EQ(test::voxels_of(back), (test::VoxelSet{{0, 0, 0}, {1, 1, 1}, {3, 2, 1}}));
  EXPECT_TRUE(core::is_mask(back));
  EXPECT_TRUE(core::stored_bounds(core::Volume()).is_empty());
}
