#include "libcore/tetmesh/label_stages/run_length.h"

#include <gtest/gtest.h>

#include <random>

namespace core::label_stages {
namespace {

TEST(RunLength, HandBuiltRuns) {
  const std::vector<std::int32_t> dense = {-1, -1, -1, 4, 4, -1, 7, 7, 7, 7};
  const Runs runs = encode_runs(dense);
  EXPECT_EQ(runs.size, 10u);
  EXPECT_EQ(runs.values, (std::vector<std::int32_t>{-1, 4, -1, 7}));
  EXPECT_EQ(runs.lengths, (std::vector<std::uint32_t>{3, 2, 1, 4}));
  EXPECT_EQ(decode_runs(runs), dense);
}

TEST(RunLength, EmptyAndSingle) {
  EXPECT_TRUE(decode_runs(encode_runs({})).empty());
  const Runs one = encode_runs({42});
  EXPECT_EQ(one.values.size(), 1u);
  EXPECT_EQ(decode_runs(one), std::vector<std::int32_t>{42});
}

TEST(RunLength, RandomArraysComeBackExactly) {
  std::mt19937 generator(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::int32_t> dense(generator() % 5000);
    std::int32_t value = -1;
    for (auto& v : dense) {
      if (generator() % 8 == 0) value = static_cast<std::int32_t>(generator() % 5) - 1;
      v = value;
    }
    const Runs runs = encode_runs(dense);
    std::size_t total = 0;
    for (std::size_t r = 0; r < runs.lengths.size(); ++r) {
      total += runs.lengths[r];
      if (r > 0) {
        EXPECT_NE(runs.values[r], runs.values[r - 1]);  // maximal runs
      }
    }
    EXPECT_EQ(total, dense.size());
    EXPECT_EQ(decode_runs(runs), dense);
  }
}

}  // namespace
}  // namespace core::label_stages
