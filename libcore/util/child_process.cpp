#include "libcore/util/child_process.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>

#include "libcore/errors.h"

namespace core {
namespace {

// The parent's interrupt handlers (atomic_output's temporary-file cleanup) belong to the parent: a
// child that kept them would print the interrupt line a second time for the same outputs.
void restore_default_interrupts() {
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    sigaction(signal_number, nullptr, &current);
    if (current.sa_handler != SIG_IGN) std::signal(signal_number, SIG_DFL);
  }
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void child_main(int fd, const std::function<std::string()>& work) {
  int code = 0;
  try {
    const std::string bytes = work();
    // The length first: the parent tells a whole message from one cut short by a crash.
    const std::uint64_t size = bytes.size();
    code = write_all(fd, reinterpret_cast<const char*>(&size), sizeof size) && write_all(fd, bytes.data(), bytes.size())
               ? 0
               : 2;
  } catch (...) {
    code = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);  // no destructors or atexit handlers of the parent's objects
}

}  // namespace

ChildOutcome run_in_child(const std::function<std::string()>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw ProcessingError("cannot make a pipe: " + std::string(std::strerror(errno)));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    throw ProcessingError("cannot start a child process: " + why);
  }
  if (pid == 0) {
    restore_default_interrupts();
    ::close(fds[0]);
    child_main(fds[1], work);
  }
  ::close(fds[1]);
  std::string received;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    received.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0)
    if (errno != EINTR) throw ProcessingError("cannot wait for a child process: " + std::string(std::strerror(errno)));

  ChildOutcome outcome;
  outcome.peak_memory_bytes = usage.ru_maxrss > 0 ? static_cast<std::size_t>(usage.ru_maxrss) * 1024 : 0;
  if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
    return outcome;
  }
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::uint64_t size = 0;
  if (outcome.exit_code == 0 && received.size() >= sizeof size) {
    std::memcpy(&size, received.data(), sizeof size);
    if (received.size() - sizeof size == size) {
      outcome.is_finished = true;
      received.erase(0, sizeof size);
      outcome.bytes = std::move(received);
    }
  }
  return outcome;
}

}  // namespace core
