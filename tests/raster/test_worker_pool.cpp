// The thread pool every parallel stage runs on (raster/worker_pool.h):
// every index runs exactly once, exceptions come back the same for any
// thread count, and a loop inside a loop body runs inline.
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "raster/worker_pool.h"

namespace sl::raster {
namespace {

TEST(WorkerPool, ThreadCountIsTheRequestOrOnePerCore) {
  EXPECT_EQ(WorkerPool(1).threads(), 1);
  EXPECT_EQ(WorkerPool(5).threads(), 5);
  EXPECT_EQ(WorkerPool(0).threads(), availableCores());
  EXPECT_GE(availableCores(), 1);
}

TEST(WorkerPool, EveryIndexRunsExactlyOnce) {
  for (const int threads : {1, 2, 3, 8}) {
    WorkerPool pool(threads);
    for (const size_t count : {size_t(0), size_t(1), size_t(2), size_t(7), size_t(1000)}) {
      std::vector<std::atomic<int>> runs(count);
      pool.parallelFor(count, [&](size_t i) { runs[i].fetch_add(1); });
      for (size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " threads, index " << i;
    }
  }
}

TEST(WorkerPool, ManyLoopsInARowSeeEachOthersResults) {
  // Each loop reads what the previous one wrote: the pool must make a loop's
  // writes visible to the next loop on whichever thread runs it.
  WorkerPool pool(4);
  std::vector<int> previous(257, 0), current(257, 0);
  for (int round = 0; round < 200; ++round) {
    pool.parallelFor(current.size(), [&](size_t i) {
      current[i] = previous[(i + 1) % previous.size()] == round ? round + 1 : -1;
    });
    std::swap(previous, current);
  }
  for (const int v : previous) EXPECT_EQ(v, 200);
}

TEST(WorkerPool, UsesMoreThanOneThreadWhenAsked) {
  WorkerPool pool(3);
  std::vector<std::thread::id> ids(3);
  // Every body waits until three distinct threads have arrived, so the loop
  // can only finish if the pool really runs three at once.
  std::atomic<int> arrived{0};
  pool.parallelFor(3, [&](size_t i) {
    ids[i] = std::this_thread::get_id();
    arrived.fetch_add(1);
    while (arrived.load() < 3) std::this_thread::yield();
  });
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_NE(ids[1], ids[2]);
  EXPECT_NE(ids[0], ids[2]);
}

TEST(WorkerPool, RethrowsTheLowestThrowingIndexForAnyThreadCount) {
  for (const int threads : {1, 2, 8}) {
    WorkerPool pool(threads);
    try {
      pool.parallelFor(500, [](size_t i) {
        if (i % 100 == 37) throw std::runtime_error("index " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 37") << threads << " threads";
    }
    // The pool still works after a loop that threw.
    std::atomic<int> sum{0};
    pool.parallelFor(10, [&](size_t i) { sum += int(i); });
    EXPECT_EQ(sum.load(), 45);
  }
}

TEST(WorkerPool, NestedLoopRunsInlineWithoutDeadlock) {
  WorkerPool outer(2), inner(2);
  std::vector<std::atomic<int>> runs(16 * 16);
  outer.parallelFor(16, [&](size_t i) {
    const std::thread::id thread = std::this_thread::get_id();
    outer.parallelFor(16, [&](size_t j) {
      EXPECT_EQ(std::this_thread::get_id(), thread);
      runs[i * 16 + j].fetch_add(1);
    });
    // Another pool's loop inside a body runs inline too (a count of 1 would
    // run inline anyway, so several indices).
    inner.parallelFor(4, [&](size_t) { EXPECT_EQ(std::this_thread::get_id(), thread); });
  });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
}

}  // namespace
}  // namespace sl::raster
