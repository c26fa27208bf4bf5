// run_in_child: the work's bytes come back whole; an abort() (what a failed assertion does), a
// crash or an exception in the work ends only the child, and the parent hears how.
#include "libcore/util/child_process.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>

TEST(RunInChild, TheWorksBytesComeBackWhole) {
  std::string big(3 << 20, 'x');  // more than a pipe holds
  big[12345] = '\0';
  const core::ChildOutcome outcome = core::run_in_child([&big] { return big; });
  EXPECT_TRUE(outcome.is_finished);
  EXPECT_EQ(outcome.signal, 0);
  EXPECT_EQ(outcome.bytes, big);
  EXPECT_GT(outcome.peak_memory_bytes, 0u);
}

TEST(RunInChild, AnAbortEndsOnlyTheChild) {
  const core::ChildOutcome outcome = core::run_in_child([]() -> std::string { std::abort(); });
  EXPECT_FALSE(outcome.is_finished);
  EXPECT_EQ(outcome.signal, SIGABRT);
  // The parent goes on, and the next child works.
  EXPECT_EQ(core::run_in_child([] { return std::string("again"); }).bytes, "again");
}

TEST(RunInChild, ACrashIsItsSignal) {
  const core::ChildOutcome outcome = core::run_in_child([]() -> std::string {
    std::raise(SIGSEGV);
    return "never";
  });
  EXPECT_FALSE(outcome.is_finished);
  EXPECT_EQ(outcome.signal, SIGSEGV);
}

TEST(RunInChild, AnExceptionIsExitCodeOne) {
  const core::ChildOutcome outcome = core::run_in_child([]() -> std::string { throw std::runtime_error("no"); });
  EXPECT_FALSE(outcome.is_finished);
  EXPECT_EQ(outcome.signal, 0);
  EXPECT_EQ(outcome.exit_code, 1);
}

TEST(RunInChild, TheChildSeesTheParentsMemoryButCannotChangeIt) {
  int value = 7;
  const core::ChildOutcome outcome = core::run_in_child([&value] {
    value = 8;
    return std::to_string(value);
  });
  EXPECT_EQ(outcome.bytes, "8");
  EXPECT_EQ(value, 7);
}

namespace {
extern "C" void note_and_go_on(int) {}
}  // namespace

TEST(RunInChild, TheParentsInterruptHandlersStayWithTheParent) {
  struct sigaction handler {
  }, previous_term{}, previous_hup{};
  handler.sa_handler = note_and_go_on;
  sigemptyset(&handler.sa_mask);
  sigaction(SIGTERM, &handler, &previous_term);
  struct sigaction ignore = handler;
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGHUP, &ignore, &previous_hup);
  // A handled signal ends the child as if it had no handler; an ignored one stays ignored.
  const core::ChildOutcome terminated = core::run_in_child([]() -> std::string {
    std::raise(SIGTERM);
    return "survived";
  });
  const core::ChildOutcome hung_up = core::run_in_child([]() -> std::string {
    std::raise(SIGHUP);
    return "survived";
  });
  sigaction(SIGTERM, &previous_term, nullptr);
  sigaction(SIGHUP, &previous_hup, nullptr);
  EXPECT_FALSE(terminated.is_finished);
  EXPECT_EQ(terminated.signal, SIGTERM);
  EXPECT_TRUE(hung_up.is_finished);
  EXPECT_EQ(hung_up.bytes, "survived");
}
