#include "tests/support/test_support.h"

#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace test {

TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base && *base ? base : "/tmp") + "/medmesh-test-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!mkdtemp(buffer.data())) throw std::runtime_error("mkdtemp failed");
  path_ = buffer.data();
}

TempDir::~TempDir() {
  const std::string command = "rm -rf '" + path_ + "'";
  [[maybe_unused]] int ignored = std::system(command.c_str());
}

CommandResult run(const std::string& command) {
  TempDir dir;
  const std::string out = dir.file("out"), err = dir.file("err");
  const std::string full = "{ " + command + " ; } >'" + out + "' 2>'" + err + "'";
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out);
  result.err = read_file(err);
  return result;
}

bool has_python_module(const std::string& module) {
  return run(std::string(python) + " -c 'import " + module + "'").exit_code == 0;
}

bool has_program(const std::string& program) { return run("command -v " + program).exit_code == 0; }

bool run_python(const std::string& script, std::string* out) {
  TempDir dir;
  write_file(dir.file("script.py"), script);
  const CommandResult result = run(std::string(python) + " '" + dir.file("script.py") + "'");
  if (out) *out = result.out;
  if (result.exit_code != 0) {
    ADD_FAILURE() << "python failed (" << result.exit_code << "):\n" << result.err;
    return false;
  }
  return true;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

bool file_exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

std::vector<std::string> list_folder(const std::string& folder) {
  std::vector<std::string> names;
  if (DIR* dir = opendir(folder.c_str())) {
    while (dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(dir);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string tool(const std::string& name) { return std::string(MEDMESH_TOOLS_DIR) + "/" + name; }

}  // namespace test
