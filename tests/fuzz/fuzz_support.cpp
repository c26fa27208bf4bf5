#include "tests/fuzz/fuzz_support.h"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "libcore/io/log.h"

namespace fuzz {

const std::string& sandbox() {
  // Never destroyed: the exit handler that removes the folder runs after static destructors.
  static const std::string* const folder = [] {
    // TMPDIR, else /dev/shm (memory: files cost no disk journal), else /tmp.
    const char* tmp = std::getenv("TMPDIR");
    const std::string base = tmp && *tmp ? tmp : access("/dev/shm", W_OK | X_OK) == 0 ? "/dev/shm" : "/tmp";
    auto* pattern = new std::string(base + "/medmesh-fuzz.XXXXXX");
    if (!mkdtemp(pattern->data())) throw std::runtime_error("cannot make the fuzz sandbox " + *pattern);
    std::atexit([] {
      clear_sandbox();
      rmdir(sandbox().c_str());
    });
    return pattern;
  }();
  return *folder;
}

std::string write_file(const std::string& name, std::string_view bytes) {
  const std::string path = sandbox() + "/" + name;
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot write " + path);
  for (std::size_t at = 0; at < bytes.size();) {
    const ssize_t wrote = write(fd, bytes.data() + at, bytes.size() - at);
    if (wrote <= 0) {
      close(fd);
      throw std::runtime_error("cannot write " + path);
    }
    at += static_cast<std::size_t>(wrote);
  }
  close(fd);
  return path;
}

namespace {

constexpr std::string_view marker = "#FILE ";

bool is_safe_name(std::string_view name) {
  if (name.empty() || name.size() > 40 || name[0] == '.') return false;
  for (const char c : name) {
    const bool is_ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!is_ok) return false;
  }
  return true;
}

}  // namespace

std::vector<InputFile> split_files(std::string_view input, const std::string& default_name) {
  std::vector<InputFile> files;
  std::string name = default_name;
  std::size_t at = 0;
  if (input.substr(0, marker.size()) == marker) {
    const std::size_t end = input.find('\n');
    if (end != std::string_view::npos && is_safe_name(input.substr(marker.size(), end - marker.size()))) {
      name = std::string(input.substr(marker.size(), end - marker.size()));
      at = end + 1;
    }
  }
  const std::string separator = "\n" + std::string(marker);
  for (;;) {
    std::size_t next = input.find(separator, at);
    while (next != std::string_view::npos) {  // a marker must name a file; else
                                              // it is content
      const std::size_t name_at = next + separator.size(), end = input.find('\n', name_at);
      if (end != std::string_view::npos && is_safe_name(input.substr(name_at, end - name_at))) break;
      next = input.find(separator, next + 1);
    }
    files.push_back({name, input.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at)});
    if (next == std::string_view::npos || files.size() == 16) break;
    const std::size_t name_at = next + separator.size(), end = input.find('\n', name_at);
    name = std::string(input.substr(name_at, end - name_at));
    at = end + 1;
  }
  return files;
}

namespace {
// A file the last input left in the sandbox, with its bytes (the readers make and change none).
struct SandboxFile {
  std::string name, bytes;
  bool is_in_input = false;
};
std::vector<SandboxFile>& files_in_sandbox() {
  static auto* const files = new std::vector<SandboxFile>;
  return *files;
}
}  // namespace

std::string write_files(std::string_view input, const std::string& default_name) {
  // The sandbox is reused: a file of the last input that this one also has is rewritten only when
  // its bytes changed (a mutation mostly changes one file of a series), the others are removed
  // (creating and removing files costs more than most inputs' parsing). The list is updated in
  // place: an input that allocates more than it frees makes libFuzzer run a leak check after it.
  const std::vector<InputFile> files = split_files(input, default_name);
  std::vector<SandboxFile>& sandbox_files = files_in_sandbox();
  for (SandboxFile& f : sandbox_files) f.is_in_input = false;
  for (const InputFile& file : files) {
    const auto old = std::find_if(sandbox_files.begin(), sandbox_files.end(),
                                  [&](const SandboxFile& f) { return f.name == file.name; });
    if (old != sandbox_files.end() && old->is_in_input) continue;  // named twice: the first one wins
    if (old == sandbox_files.end()) {
      write_file(file.name, file.bytes);
      sandbox_files.push_back({file.name, std::string(file.bytes), true});
    } else {
      if (old->bytes != file.bytes) {
        write_file(file.name, file.bytes);
        old->bytes.assign(file.bytes);
      }
      old->is_in_input = true;
    }
  }
  for (const SandboxFile& f : sandbox_files)
    if (!f.is_in_input) unlink((sandbox() + "/" + f.name).c_str());
  sandbox_files.erase(
      std::remove_if(sandbox_files.begin(), sandbox_files.end(), [](const SandboxFile& f) { return !f.is_in_input; }),
      sandbox_files.end());
  return sandbox() + "/" + files.front().name;
}

bool is_verbose() {
  static const bool verbose = std::getenv("MEDMESH_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

namespace {
// The readers' warnings (a missing slice, an assumed spacing...) are written to stderr, a system
// call or more per input, and fill the fuzz log: quiet unless MEDMESH_FUZZ_VERBOSE is set. The
// warning's message is still made, so the code that makes it still runs.
const bool are_warnings_quiet = [] {
  if (!is_verbose()) core::log::set_level(core::log::Level::quiet);
  return true;
}();
}  // namespace

void clear_sandbox() {
  DIR* folder = opendir(sandbox().c_str());
  if (!folder) return;
  while (const dirent* entry = readdir(folder)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") unlink((sandbox() + "/" + name).c_str());
  }
  closedir(folder);
  files_in_sandbox().clear();
}

}  // namespace fuzz
