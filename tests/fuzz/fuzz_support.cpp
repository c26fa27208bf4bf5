#include "tests/fuzz/fuzz_support.h"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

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
// The files the last input left in the sandbox (the readers make none of their own).
std::vector<std::string>& files_in_sandbox() {
  static auto* const names = new std::vector<std::string>;
  return *names;
}
}  // namespace

std::string write_files(std::string_view input, const std::string& default_name) {
  // The sandbox is reused: a file of the last input that this one also has is rewritten in place,
  // the others are removed (creating and removing files costs more than most inputs' parsing).
  const std::vector<InputFile> files = split_files(input, default_name);
  std::vector<std::string> written;
  for (const InputFile& file : files) {
    if (std::find(written.begin(), written.end(), file.name) != written.end()) continue;  // first one wins
    write_file(file.name, file.bytes);
    written.push_back(file.name);
  }
  for (const std::string& name : files_in_sandbox())
    if (std::find(written.begin(), written.end(), name) == written.end()) unlink((sandbox() + "/" + name).c_str());
  files_in_sandbox() = std::move(written);
  return sandbox() + "/" + files.front().name;
}

bool is_verbose() {
  static const bool verbose = std::getenv("MEDMESH_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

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
