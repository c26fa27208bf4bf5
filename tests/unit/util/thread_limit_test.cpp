// ThreadLimit bounds TBB's parallelism while it lives and lifts the bound after; 0 sets none. Read
// back through TBB's own global_control value. (A run of vol2tet --threads 1 shows 5 threads: the
// main one and log4cplus's pool of 4, which OpenVDB's logging starts at load time and which only
// waits.)

#include "libcore/util/thread_limit.h"

#include <gtest/gtest.h>

#include <thread>

namespace {

TEST(ThreadLimit, BoundsTbbWhileItLives) {
  const int unbounded = core::tbb_thread_bound();
  ASSERT_GE(unbounded, 1);
  {
    const core::ThreadLimit limit(1);
    EXPECT_EQ(core::tbb_thread_bound(), 1);
  }
  EXPECT_EQ(core::tbb_thread_bound(), unbounded);
  {
    const core::ThreadLimit none(0);
    EXPECT_EQ(core::tbb_thread_bound(), unbounded);
  }
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores >= 2) {
    const core::ThreadLimit two(2);
    EXPECT_EQ(core::tbb_thread_bound(), 2);
  }
}

}  // namespace
