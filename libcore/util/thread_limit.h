#pragma once
//! \file A bound on TBB's worker threads for as long as an object lives: OpenVDB (and TBB through it)
//! runs its own pool, which the tools' thread counts must bound too. The header names no TBB type, so
//! the tools need not see TBB.

#include <memory>

namespace core {

class ThreadLimit {
 public:
  //! \param threads at most this many threads for TBB's parallel loops while the object lives; 0 or
  //!   less = no bound (all cores)
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Control;
  std::unique_ptr<Control> control_;
};

//! The parallelism TBB allows now (its global_control value): what a ThreadLimit set, or all cores.
int tbb_thread_bound();

}  // namespace core
