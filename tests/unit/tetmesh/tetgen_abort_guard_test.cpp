// An abort() while the guard lives (what a failed assertion inside libtet does) ends the process
// with the contract's exit 3 and one error line naming the input; outside a guard abort() is
// abort() again.
#include "libcore/tetmesh/tetgen_abort_guard.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

#include "libcore/io/log.h"

TEST(TetgenAbortGuard, AbortBecomesExitThreeWithOneErrorLine) {
  EXPECT_EXIT(
      {
        core::log::set_tool("surf2tet");
        const core::TetgenAbortGuard guard("eye.ply");
        std::abort();
      },
      testing::ExitedWithCode(3),
      "^surf2tet: error: tetgen failed an internal consistency check \\(.*\\) \\(eye.ply\\)\n$");
}

TEST(TetgenAbortGuard, TheHandlerIsRestoredWhenTheGuardEnds) {
  EXPECT_EXIT(
      {
        { const core::TetgenAbortGuard guard("eye.ply"); }
        std::abort();
      },
      testing::KilledBySignal(SIGABRT), "");
}
