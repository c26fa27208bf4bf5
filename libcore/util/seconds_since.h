#pragma once
//! \file Wall time of a step, for the reports' timing fields.

#include <chrono>

namespace core {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace core
