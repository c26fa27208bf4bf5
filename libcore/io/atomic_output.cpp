#include "libcore/io/atomic_output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "libcore/errors.h"

namespace core::io {
namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string name_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

bool is_terminal_stdout(const std::string& path) { return path == "-" && isatty(STDOUT_FILENO); }

AtomicOutput::AtomicOutput(std::string path, bool is_binary) : path_(std::move(path)) {
  if (path_.empty()) throw OutputError("empty output path");
  if (is_stdout()) {
    if (is_binary && isatty(STDOUT_FILENO))
      throw OutputError("refusing to write binary data to a terminal", {"stdout"});
    return;
  }
  // A hidden name beside the target: same folder, so rename() never crosses file systems.
  std::string pattern = folder_of(path_) + "/." + name_of(path_) + ".tmp.XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = mkstemp(buffer.data());
  if (fd < 0) throw OutputError(std::string("cannot create output: ") + std::strerror(errno), {path_});
  close(fd);
  temp_path_ = buffer.data();
  file_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!file_) {
    discard();
    throw OutputError("cannot open output for writing", {path_});
  }
  // mkstemp makes the file 0600; outputs should get the usual umask-based permissions.
  const mode_t mask = umask(0);
  umask(mask);
  if (chmod(temp_path_.c_str(), 0666 & ~mask) != 0) {
    discard();
    throw OutputError(std::string("cannot set permissions: ") + std::strerror(errno), {path_});
  }
}

AtomicOutput::~AtomicOutput() {
  if (!is_committed_) discard();
}

std::ostream& AtomicOutput::stream() {
  if (is_stdout()) return std::cout;
  return file_;
}

void AtomicOutput::commit() {
  if (is_committed_) return;
  if (is_stdout()) {
    std::cout.flush();
    if (!std::cout) throw OutputError("write failed", {"stdout"});
    is_committed_ = true;
    return;
  }
  file_.flush();
  const bool was_written = static_cast<bool>(file_);
  file_.close();
  if (!was_written || file_.fail()) {
    discard();
    throw OutputError("write failed (disk full?)", {path_});
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    discard();
    throw OutputError(std::string("cannot replace output: ") + std::strerror(error), {path_});
  }
  is_committed_ = true;
}

void AtomicOutput::discard() noexcept {
  if (file_.is_open()) file_.close();
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
  temp_path_.clear();
}

AtomicOutput& OutputSet::add(const std::string& path, bool is_binary) {
  outputs_.push_back(std::make_unique<AtomicOutput>(path, is_binary));
  return *outputs_.back();
}

void OutputSet::commit_all() {
  for (auto& output : outputs_) output->commit();
}

}  // namespace core::io
