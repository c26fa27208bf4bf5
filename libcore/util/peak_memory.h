#pragma once
//! \file The process's peak resident memory, for reports.

#include <cstddef>

namespace core {

//! Peak resident set size of this process so far, in bytes (getrusage's ru_maxrss); 0 if unknown.
std::size_t peak_memory_bytes();

}  // namespace core
