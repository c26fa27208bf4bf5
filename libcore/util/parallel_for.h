#pragma once
//! \file A loop split over threads, for loops whose iterations are independent of one another (each
//! writes only its own outputs), so that the result never depends on the thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <utility>
#include <vector>

namespace core {

//! \brief Calls body(begin, end) on consecutive chunks covering [0, n), taken in turn by `threads`
//!   threads (the calling thread is one of them). Chunks are handed out as threads come free rather
//!   than fixed per thread, so a thread the system holds back (cores shared with other work) delays
//!   the loop by one chunk, not by its whole share. With threads <= 1, or too little work to share,
//!   it calls body(0, n) on the calling thread.
//!   `min_chunk` is the fewest iterations worth a thread: 4096 suits iterations of tens of
//!   nanoseconds; costlier ones (microseconds) can share smaller loops.
//! \pre body does not throw (a throw on a worker thread would end the program)
template <class Body>
void parallel_for(std::size_t n, int threads, std::size_t min_chunk, Body&& body) {
  min_chunk = std::max<std::size_t>(1, min_chunk);
  const std::size_t workers = std::min<std::size_t>(threads > 1 ? static_cast<std::size_t>(threads) : 1,
                                                    std::max<std::size_t>(1, n / min_chunk));
  if (workers <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  const std::size_t chunk = std::max(min_chunk, n / (8 * workers));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t begin; (begin = next.fetch_add(chunk)) < n;) body(begin, std::min(n, begin + chunk));
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t k = 1; k < workers; ++k) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
}

//! parallel_for with chunks of at least 4096 iterations: below this a thread costs more than it saves
//! on iterations of tens of nanoseconds.
template <class Body>
void parallel_for(std::size_t n, int threads, Body&& body) {
  parallel_for(n, threads, 4096, std::forward<Body>(body));
}

}  // namespace core
