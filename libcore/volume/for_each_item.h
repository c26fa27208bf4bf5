#pragma once
//! \file A loop over independent items (slices, lines) spread over threads.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace core {

//! \brief Calls body(item) for every item in [0, n) on up to `threads` threads, items taken in turn so
//!   that long and short ones balance. Each item must write only its own outputs, so the result does
//!   not depend on the thread count.
//! \pre body does not throw (a throw on a worker thread would end the program)
template <class Body>
void for_each_item(std::size_t n, int threads, Body&& body) {
  const std::size_t workers = std::min<std::size_t>(n, threads > 1 ? static_cast<std::size_t>(threads) : 1);
  if (workers <= 1) {
    for (std::size_t item = 0; item < n; ++item) body(item);
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t item = next++; item < n; item = next++) body(item);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace core
