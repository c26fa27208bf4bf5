#include "libcore/tetmesh/tetgen_switches.h"

#include "libcore/errors.h"
#include "tests/support/test_support.h"

namespace {

core::TetgenParams with_switches(const std::string& switches) {
  core::TetgenParams params;
  params.switches = switches;
  return params;
}

TEST(TetgenSwitches, KeepsTheThesisSwitchesAndAddsZeroBasedIndices) {
  EXPECT_EQ(core::tetgen_switches(with_switches("pq1.414")), "pq1.414z");
  EXPECT_EQ(core::tetgen_switches(with_switches("-pq1.414V")), "pq1.414Vz");
  EXPECT_EQ(core::tetgen_switches(with_switches("pq1.414z")), "pq1.414z");
}

TEST(TetgenSwitches, AddsThePlcSwitchFirst) {
  EXPECT_EQ(core::tetgen_switches(with_switches("q1.2")), "pq1.2z");
  EXPECT_EQ(core::tetgen_switches(with_switches("")), "pz");
  EXPECT_EQ(core::tetgen_switches(with_switches("-Y")), "pYz");
}

TEST(TetgenSwitches, BuildsQualityVolumeAndOptimizationFromNamedParameters) {
  core::TetgenParams params;
  params.radius_edge = 1.414;
  EXPECT_EQ(core::tetgen_switches(params), "pq1.414z");
  params.min_dihedral = 12.5;
  EXPECT_EQ(core::tetgen_switches(params), "pq1.414/12.5z");
  params.max_volume = 0.25;
  params.optimize = 0;
  params.with_regions = true;
  EXPECT_EQ(core::tetgen_switches(params), "pq1.414/12.5a0.25O0Az");
  // TetGen's q parser takes digits and dots only: no exponent, even for small values.
  params = {};
  params.radius_edge = 2;
  params.max_volume = 1e-5;
  EXPECT_EQ(core::tetgen_switches(params), "pq2a1e-05z");
  params = {};
  params.min_dihedral = 10;  // q alone is TetGen's default bound 2.0
  EXPECT_EQ(core::tetgen_switches(params), "pq/10z");
}

TEST(TetgenSwitches, AppendsNamedParametersToGivenSwitches) {
  core::TetgenParams params = with_switches("pY");
  params.radius_edge = 1.2;
  params.with_regions = true;
  EXPECT_EQ(core::tetgen_switches(params), "pYq1.2Az");
  params = with_switches("pq1.414A");
  params.with_regions = true;  // already there
  EXPECT_EQ(core::tetgen_switches(params), "pq1.414Az");
  // 'a' without a number (regional volume constraints) is not a fixed maximum volume.
  params = with_switches("pqaA");
  params.max_volume = 2;
  EXPECT_EQ(core::tetgen_switches(params), "pqaAa2z");
}

TEST(TetgenSwitches, RefusesAParameterGivenTwice) {
  core::TetgenParams params = with_switches("pq1.414");
  params.radius_edge = 1.2;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = with_switches("pq");
  params.min_dihedral = 5;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = with_switches("pa0.5");
  params.max_volume = 1;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = with_switches("pO3");
  params.optimize = 1;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
}

TEST(TetgenSwitches, RefusesSwitchesThatNeedOtherInputsOrLoseOutputs) {
  for (const char* refused : {"pr", "pi", "pm", "pd", "pw", "ps", "pR", "pk", "pg", "pN", "pE", "pF", "pI", "pe",
                              "pn", "pv", "ph", "po2", "p?", "-pq1.414x#", "pq1.414 V", "pU"}) {
    SCOPED_TRACE(refused);
    EXPECT_THROW(core::tetgen_switches(with_switches(refused)), core::UsageError);
  }
  // 'o' with a dihedral bound (no '2') is the optimization's angle, which is fine.
  EXPECT_EQ(core::tetgen_switches(with_switches("pqo/150")), "pqo/150z");
  // exponents belong to a, S, T and x; 'e' after 'q' is the edge switch and refused.
  EXPECT_EQ(core::tetgen_switches(with_switches("pa1e-3T1e-10")), "pa1e-3T1e-10z");
  EXPECT_THROW(core::tetgen_switches(with_switches("pq1.2e")), core::UsageError);
}

TEST(TetgenSwitches, RefusesValuesOutOfRange) {
  core::TetgenParams params;
  params.radius_edge = 0;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = {};
  params.min_dihedral = 71;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = {};
  params.max_volume = 0;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
  params = {};
  params.optimize = 10;
  EXPECT_THROW(core::tetgen_switches(params), core::UsageError);
}

}  // namespace
