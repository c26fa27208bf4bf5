#include "libcore/io/atomic_output.h"

#include "libcore/errors.h"
#include "tests/support/test_support.h"

TEST(AtomicOutput, CommitReplacesTheTarget) {
  test::TempDir dir;
  test::write_file(dir.file("out.txt"), "old");
  {
    core::io::AtomicOutput out(dir.file("out.txt"));
    out.stream() << "new";
    EXPECT_EQ(test::read_file(dir.file("out.txt")), "old");  // not visible before commit
    out.commit();
  }
  EXPECT_EQ(test::read_file(dir.file("out.txt")), "new");
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"out.txt"});
}

TEST(AtomicOutput, NoCommitLeavesThePreviousFileAndNoTemporary) {
  test::TempDir dir;
  test::write_file(dir.file("out.txt"), "old");
  {
    core::io::AtomicOutput out(dir.file("out.txt"));
    out.stream() << "half";
  }
  EXPECT_EQ(test::read_file(dir.file("out.txt")), "old");
  EXPECT_EQ(test::list_folder(dir.path()), std::vector<std::string>{"out.txt"});
}

TEST(AtomicOutput, ExceptionBeforeCommitLeavesNothing) {
  test::TempDir dir;
  try {
    core::io::AtomicOutput out(dir.file("new.txt"));
    out.stream() << "partial";
    throw std::runtime_error("failure mid-way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(test::list_folder(dir.path()).empty());
}

TEST(AtomicOutput, MissingFolderIsAnOutputError) {
  test::TempDir dir;
  try {
    core::io::AtomicOutput out(dir.file("no/such/folder/out.txt"));
    FAIL() << "expected OutputError";
  } catch (const core::OutputError& e) {
    EXPECT_NE(e.message().find("no/such/folder/out.txt"), std::string::npos) << e.message();
    EXPECT_EQ(e.code(), core::ExitCode::output);
  }
}

TEST(OutputSet, FailureOfOneLeavesNone) {
  test::TempDir dir;
  try {
    core::io::OutputSet set;
    set.add(dir.file("a.node")).stream() << "nodes";
    set.add(dir.file("missing/a.ele")).stream() << "elements";
    set.commit_all();
    FAIL() << "expected OutputError";
  } catch (const core::OutputError&) {
  }
  EXPECT_TRUE(test::list_folder(dir.path()).empty());
}
