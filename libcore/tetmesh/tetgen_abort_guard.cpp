#include "libcore/tetmesh/tetgen_abort_guard.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

#include "libcore/io/log.h"

namespace core {
namespace {

// Built before TetGen runs: the handler may only call async-signal-safe functions (write, _exit).
char g_message[1024];
std::size_t g_length = 0;
struct sigaction g_previous;

extern "C" void on_tetgen_abort(int) {
  ssize_t written = ::write(STDERR_FILENO, g_message, g_length);
  (void)written;
  ::_exit(3);  // ExitCode::processing
}

}  // namespace

TetgenAbortGuard::TetgenAbortGuard(const std::string& where) {
  const std::string line = log::tool() +
                           ": error: tetgen failed an internal consistency check (a TetGen bug on this surface; "
                           "other switches, e.g. a larger radius-edge bound, or surfrepair/surfsmooth first may avoid it) (" +
                           where + ")\n";
  g_length = std::min(line.size(), sizeof(g_message));
  std::memcpy(g_message, line.data(), g_length);
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = on_tetgen_abort;
  sigemptyset(&action.sa_mask);
  sigaction(SIGABRT, &action, &g_previous);
}

TetgenAbortGuard::~TetgenAbortGuard() { sigaction(SIGABRT, &g_previous, nullptr); }

}  // namespace core
