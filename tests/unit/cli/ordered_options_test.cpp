// Args::ordered_options(): the tool's options in command-line order, repeats included, for tools
// whose options are steps (volseg).
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "libcore/cli/tool_main.h"
#include "tests/support/test_support.h"

namespace {

using Pairs = std::vector<std::pair<std::string, std::string>>;

core::cli::Spec steps_spec() {
  return core::cli::Spec("stepstool", "a tool whose options are steps")
      .input("input", "an input")
      .optional_output("an output")
      .list("label", "select labels (repeatable)")
      .list("gaussian", "blur (repeatable)")
      .flag("keep-largest", "keep the largest component")
      .option("connectivity", 6, "a setting, not a step")
      .optional("replace", "a setting without default");
}

Pairs seen_order;
std::vector<std::string> seen_labels;

void steps_run(const core::cli::Args& args, core::cli::Report&) {
  seen_order = args.ordered_options();
  seen_labels = args.list("label");
}

// Runs the tool in-process with stdout and stderr sent to files; returns the exit code.
int run_tool(std::vector<std::string> argv) {
  test::TempDir dir;
  argv.insert(argv.begin(), "stepstool");
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  std::cout.flush();
  std::fflush(nullptr);
  const int saved_out = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
  const int out = open(dir.file("out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  dup2(out, STDOUT_FILENO);
  dup2(out, STDERR_FILENO);
  seen_order.clear();
  const int code = core::cli::tool_main(static_cast<int>(pointers.size()), pointers.data(), steps_spec, steps_run);
  std::cout.flush();
  std::fflush(nullptr);
  dup2(saved_out, STDOUT_FILENO);
  dup2(saved_err, STDERR_FILENO);
  for (int fd : {out, saved_out, saved_err}) close(fd);
  return code;
}

}  // namespace

TEST(OrderedOptions, KeepCommandLineOrderAndRepeats) {
  ASSERT_EQ(run_tool({"in.vdb", "--label", "14", "--gaussian", "2,1", "--keep-largest", "--label", "3", "-o", "o.vdb",
                      "--keep-largest", "--gaussian=1"}),
            0);
  EXPECT_EQ(seen_order, (Pairs{{"label", "14"},
                               {"gaussian", "2,1"},
                               {"keep-largest", "true"},
                               {"label", "3"},
                               {"keep-largest", "true"},
                               {"gaussian", "1"}}));
  // The per-option view is unchanged.
  EXPECT_EQ(seen_labels, (std::vector<std::string>{"14", "3"}));
}

TEST(OrderedOptions, ReversedCommandLineGivesReversedOrder) {
  ASSERT_EQ(run_tool({"in.vdb", "--gaussian", "2", "--label", "14"}), 0);
  EXPECT_EQ(seen_order, (Pairs{{"gaussian", "2"}, {"label", "14"}}));
  ASSERT_EQ(run_tool({"in.vdb", "--label", "14", "--gaussian", "2"}), 0);
  EXPECT_EQ(seen_order, (Pairs{{"label", "14"}, {"gaussian", "2"}}));
}

TEST(OrderedOptions, SettingsAreListedCommonOptionsAndPositionalsAreNot) {
  ASSERT_EQ(run_tool({"--json", "in.vdb", "--connectivity", "26", "-q", "--label", "1", "--threads", "1", "--replace",
                      "7", "-o", "x.vdb"}),
            0);
  EXPECT_EQ(seen_order, (Pairs{{"connectivity", "26"}, {"label", "1"}, {"replace", "7"}}));
}

TEST(OrderedOptions, EmptyWhenNoOptionIsGiven) {
  ASSERT_EQ(run_tool({"in.vdb", "-o", "x.vdb"}), 0);
  EXPECT_TRUE(seen_order.empty());
}
