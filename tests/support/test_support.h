#pragma once
//! \file Helpers shared by the unit tests: temporary folders, running commands, external references.

#include <gtest/gtest.h>

#include <string>

namespace test {

//! A fresh folder under $TMPDIR, removed with everything in it when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string out;  //!< stdout
  std::string err;  //!< stderr
};

//! Runs a shell command, capturing stdout and stderr.
CommandResult run(const std::string& command);

//! Debian's python (with python3-vtk9, python3-meshio), never a python first on PATH.
constexpr const char* python = "/usr/bin/python3";
//! Whether `/usr/bin/python3 -c "import MODULE"` works.
bool has_python_module(const std::string& module);
//! Whether a program is on PATH.
bool has_program(const std::string& program);
//! Runs a Python script with Debian's python; fails the test (returns false) when it exits non-zero.
bool run_python(const std::string& script, std::string* out = nullptr);

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& content);
bool file_exists(const std::string& path);
//! Files in `folder` (names only, sorted), to check that no temporary or partial output is left.
std::vector<std::string> list_folder(const std::string& folder);

//! Path of a built tool (e.g. "tetquality").
std::string tool(const std::string& name);

}  // namespace test

//! Skips the test with a message when `module` is not importable by /usr/bin/python3.
#define REQUIRE_PYTHON_MODULE(module) \
  if (!test::has_python_module(module)) GTEST_SKIP() << "python module " module " not installed (scripts/install-deps)"
#define REQUIRE_PROGRAM(program) \
  if (!test::has_program(program)) GTEST_SKIP() << "program " program " not installed (scripts/install-deps)"
