#include "libcore/io/atomic_output.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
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

// The temporary files being written, for the signal handler: SIGINT, SIGTERM or SIGHUP in the
// middle of a write removes them (unlink is async-signal-safe), then the signal kills the process
// as it would have, after one error line naming the output. Slots hold malloc'd "TEMP\0TARGET"
// strings; whoever exchanges one out owns it.
constexpr std::size_t temp_slots = 64;
std::atomic<char*> temp_paths[temp_slots];

void write_text(const char* text) {
  if (write(STDERR_FILENO, text, std::strlen(text)) < 0) return;
}

extern "C" void remove_temporaries_and_die(int signal_number) {
  bool is_told = false;
  for (auto& slot : temp_paths) {
    char* path = slot.exchange(nullptr);
    if (!path) continue;
    unlink(path);
    if (is_told) continue;
    is_told = true;
    write_text(program_invocation_short_name);
    write_text(signal_number == SIGINT ? ": error: interrupted (SIGINT), output not written ("
                                       : ": error: terminated by a signal, output not written (");
    write_text(path + std::strlen(path) + 1);
    write_text(")\n");
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void install_signal_cleanup() {
  static const bool is_installed = [] {
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_die;
    sigemptyset(&action.sa_mask);
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction previous {};
      sigaction(signal_number, nullptr, &previous);
      if (previous.sa_handler == SIG_IGN) continue;  // nohup and background jobs keep ignoring it
      sigaction(signal_number, &action, nullptr);
    }
    return true;
  }();
  (void)is_installed;
}

int register_temporary(const std::string& path, const std::string& target) {
  install_signal_cleanup();
  char* copy = static_cast<char*>(std::malloc(path.size() + target.size() + 2));
  if (!copy) return -1;
  std::memcpy(copy, path.c_str(), path.size() + 1);
  std::memcpy(copy + path.size() + 1, target.c_str(), target.size() + 1);
  for (std::size_t i = 0; i < temp_slots; ++i) {
    char* empty = nullptr;
    if (temp_paths[i].compare_exchange_strong(empty, copy)) return static_cast<int>(i);
  }
  std::free(copy);  // more than 64 outputs at once: these are not cleaned up on a signal
  return -1;
}

void forget_temporary(int slot) {
  if (slot >= 0) std::free(temp_paths[static_cast<std::size_t>(slot)].exchange(nullptr));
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
  slot_ = register_temporary(temp_path_, path_);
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
  forget_temporary(slot_);
  slot_ = -1;
  is_committed_ = true;
}

void AtomicOutput::discard() noexcept {
  if (file_.is_open()) file_.close();
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
  forget_temporary(slot_);
  slot_ = -1;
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
