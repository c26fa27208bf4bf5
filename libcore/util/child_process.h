#pragma once
//! \file Work run in a child process, for library code that may end the process instead of
//! failing (a failed assertion inside a third-party library calls abort()): the child's end,
//! whatever it is, is reported to the caller, which can go on.

#include <cstddef>
#include <functional>
#include <string>

namespace core {

struct ChildOutcome {
  bool is_finished = false;           //!< the work returned and its bytes arrived whole
  int signal = 0;                     //!< the signal that ended the child (SIGABRT for a failed assertion), else 0
  int exit_code = 0;                  //!< the child's exit code when it exited without finishing the work
  std::string bytes;                  //!< what the work returned, when is_finished
  std::size_t peak_memory_bytes = 0;  //!< the child's peak resident memory
};

//! \brief Runs `work` in a forked child and returns what it returned. The child shares the parent's
//!   file descriptors (its stdout and stderr are the parent's); an exception from `work` ends the
//!   child with exit code 1, a signal as that signal.
//! \pre Called from one thread at a time; `work` uses only what fork() gives a child (no threads of
//!   the parent, no locks they may hold)
//! \throw ProcessingError when the child cannot be made or its bytes cannot be read
ChildOutcome run_in_child(const std::function<std::string()>& work);

}  // namespace core
