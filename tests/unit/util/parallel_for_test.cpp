// parallel_for: every index in [0, n) is visited exactly once, in chunks of consecutive indices, for
// any thread count and chunk size, and a loop too small to share runs as one chunk on the caller.

#include "libcore/util/parallel_for.h"

#include <gtest/gtest.h>

#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace {

// The chunks parallel_for hands out, and how often each index was visited.
struct Visits {
  std::vector<int> count;
  std::vector<std::pair<std::size_t, std::size_t>> chunks;
  std::vector<std::thread::id> threads;
};

Visits run(std::size_t n, int threads, std::size_t min_chunk) {
  Visits v;
  v.count.assign(n, 0);
  std::mutex mutex;
  core::parallel_for(n, threads, min_chunk, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) ++v.count[i];  // chunks are disjoint: no lock needed
    std::lock_guard<std::mutex> lock(mutex);
    v.chunks.emplace_back(begin, end);
    v.threads.push_back(std::this_thread::get_id());
  });
  return v;
}

TEST(ParallelFor, VisitsEveryIndexOnceForAnyThreadCountAndChunk) {
  for (const std::size_t n : {0u, 1u, 63u, 64u, 65u, 1000u, 100000u})
    for (const int threads : {0, 1, 2, 3, 8})
      for (const std::size_t min_chunk : {0u, 1u, 64u, 4096u}) {
        const Visits v = run(n, threads, min_chunk);
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(v.count[i], 1) << "n " << n << " threads " << threads << " chunk " << min_chunk << " index " << i;
        for (const auto& [begin, end] : v.chunks) {
          EXPECT_LE(begin, end);
          EXPECT_LE(end, n);
        }
      }
}

TEST(ParallelFor, SmallLoopsRunAsOneChunkOnTheCaller) {
  const Visits v = run(100, 4, 64);  // 100 / 64 = 1 worker
  ASSERT_EQ(v.chunks.size(), 1u);
  EXPECT_EQ(v.chunks[0], std::make_pair(std::size_t{0}, std::size_t{100}));
  EXPECT_EQ(v.threads[0], std::this_thread::get_id());
  // The default chunk of 4096 keeps a loop of 5000 on one thread too.
  std::vector<std::pair<std::size_t, std::size_t>> chunks;
  core::parallel_for(5000, 4, [&](std::size_t begin, std::size_t end) { chunks.emplace_back(begin, end); });
  ASSERT_EQ(chunks.size(), 1u);
  EXPECT_EQ(chunks[0].second, 5000u);
}

TEST(ParallelFor, SmallChunksShareALoopBetweenThreads) {
  const Visits v = run(1024, 2, 64);  // 16 chunks of 64 between two workers
  EXPECT_EQ(v.chunks.size(), 16u);
  for (const auto& [begin, end] : v.chunks) EXPECT_EQ(end - begin, 64u);
}

}  // namespace
