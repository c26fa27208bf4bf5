#pragma once
//! \file Debian's libtet is built with assertions on: an internal check failing inside TetGen calls
//! abort(), which would end the tool with SIGABRT (exit 134) instead of the contract's exit 3.
//! While a guard lives, SIGABRT writes the contract's one error line and exits 3. TetGen's state
//! after a failed assertion cannot be trusted, so the process ends there rather than unwinding;
//! nothing has been written yet at that point, so no partial output is left.

#include <string>

namespace core {

class TetgenAbortGuard {
 public:
  //! \param where the input named in the error line
  explicit TetgenAbortGuard(const std::string& where);
  ~TetgenAbortGuard();
  TetgenAbortGuard(const TetgenAbortGuard&) = delete;
  TetgenAbortGuard& operator=(const TetgenAbortGuard&) = delete;
};

}  // namespace core
