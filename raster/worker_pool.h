// The threads every parallel stage runs on: a fixed set of workers that
// share out the indices of one loop at a time, with the calling thread
// working too.
//
// Why our own pool and not oneTBB's: it is small enough to read beside the
// stages, it needs nothing but the standard library's threads, mutex and
// atomics, and ThreadSanitizer sees every hand-off in it (a task passed
// between the workers of an uninstrumented libtbb.so looks like a race to
// TSan, tools/tsan.sh). What the loops compute never depends on which thread
// runs an index: each index writes only what it owns.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sl::raster {

// The number of cores this process may run on (its CPU affinity), at least 1.
int availableCores();

class WorkerPool {
 public:
  // threads: how many threads run a loop, the caller included; 0 means one
  // per available core. More threads than cores are allowed (the
  // determinism tests run 8 on 2 cores).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }

  // Runs body(i) for every i in [0, count) and returns when all are done.
  // Indices are claimed in increasing order from a shared counter. If bodies
  // throw, claiming stops at the first throw, and the exception of
  // the lowest throwing index is rethrown here (the same one for any thread
  // count, since every lower index was claimed, and so run, before it). A
  // call from inside a body (of any pool) runs its loop on the calling
  // thread alone.
  void parallelFor(size_t count, const std::function<void(size_t)>& body);

 private:
  void workerLoop();
  void runClaimedIndices();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;  // a new loop, or stopping
  std::condition_variable done_;  // the last worker left the loop
  uint64_t loop_ = 0;             // loops started; a worker runs each once
  bool stopping_ = false;
  size_t busyWorkers_ = 0;

  // The current loop: written under mutex_ before loop_ advances, so a
  // worker that saw the new loop_ sees them.
  const std::function<void(size_t)>* body_ = nullptr;
  size_t count_ = 0;
  std::atomic<size_t> next_{0};
  size_t errorIndex_ = 0;
  std::exception_ptr error_;
};

}  // namespace sl::raster
