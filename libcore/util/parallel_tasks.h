#pragma once
//! \file A few coarse tasks (passes over a mesh, regions, pieces of a file) shared by threads, each
//! thread with its own scratch. parallel_for (parallel_for.h) is for many fine iterations; this is
//! for tasks worth a thread each. Results must go to each task's own slot, so that they never depend
//! on the thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace core {

//! \brief Calls body(task, worker) for every task in [0, n): tasks are taken in ascending order as
//!   threads come free; `worker` (in [0, workers)) names the calling thread, for its scratch.
//!   `threads` <= 1, or one task, runs everything on the calling thread as worker 0.
//! \return nothing; if tasks throw, the exception of the lowest such task is rethrown here once
//!   every task below it has run (the same error for any thread count)
template <class Body>
void parallel_tasks(std::size_t n, int threads, Body&& body) {
  const std::size_t workers = std::min<std::size_t>(threads > 1 ? static_cast<std::size_t>(threads) : 1, n);
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::size_t failed_task = n;  // lowest task that threw; tasks above it need not run
  std::exception_ptr failure;
  auto work = [&](std::size_t worker) {
    for (std::size_t task; (task = next.fetch_add(1)) < n;) {
      {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (task > failed_task) break;
      }
      try {
        body(task, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (task < failed_task) failed_task = task, failure = std::current_exception();
      }
    }
  };
  if (workers <= 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (std::size_t k = 1; k < workers; ++k) pool.emplace_back(work, k);
    work(0);
    for (auto& thread : pool) thread.join();
  }
  if (failure) std::rethrow_exception(failure);
}

//! The number of workers parallel_tasks(n, threads, ...) uses: the scratch a caller needs.
inline std::size_t parallel_task_workers(std::size_t n, int threads) {
  return std::max<std::size_t>(1, std::min<std::size_t>(threads > 1 ? static_cast<std::size_t>(threads) : 1, n));
}

}  // namespace core
