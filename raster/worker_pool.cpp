#include "raster/worker_pool.h"

#include <sched.h>

#include <utility>

namespace sl::raster {

namespace {
// True while this thread runs a loop body: a nested parallelFor then runs
// inline instead of waiting for workers that are busy with the outer loop.
thread_local bool insideLoop = false;

struct InsideLoop {
  bool outer = insideLoop;
  InsideLoop() { insideLoop = true; }
  ~InsideLoop() { insideLoop = outer; }
};
}  // namespace

int availableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware > 0 ? int(hardware) : 1;
}

WorkerPool::WorkerPool(int threads) {
  const int total = threads > 0 ? threads : availableCores();
  workers_.reserve(size_t(total - 1));
  for (int t = 1; t < total; ++t) workers_.emplace_back([this] { workerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerPool::parallelFor(size_t count, const std::function<void(size_t)>& body) {
  if (count == 0) return;
  if (workers_.empty() || count == 1 || insideLoop) {
    const InsideLoop inside;
    for (size_t i = 0; i < count; ++i) body(i);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    body_ = &body;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    error_ = nullptr;
    busyWorkers_ = workers_.size();
    ++loop_;
  }
  wake_.notify_all();
  runClaimedIndices();
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return busyWorkers_ == 0; });
    body_ = nullptr;
    error = std::exchange(error_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void WorkerPool::workerLoop() {
  uint64_t loopsRun = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || loop_ != loopsRun; });
      if (stopping_) return;
      loopsRun = loop_;
    }
    runClaimedIndices();
    std::lock_guard lock(mutex_);
    if (--busyWorkers_ == 0) done_.notify_one();
  }
}

void WorkerPool::runClaimedIndices() {
  const InsideLoop inside;
  for (;;) {
    const size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count_) return;
    try {
      (*body_)(i);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_ || i < errorIndex_) {
        error_ = std::current_exception();
        errorIndex_ = i;
      }
      next_.store(count_, std::memory_order_relaxed);  // claim nothing more
    }
  }
}

}  // namespace sl::raster
