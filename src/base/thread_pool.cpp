#include "base/thread_pool.hpp"

#include <algorithm>

namespace ptnsb {
namespace {

// ThreadPool::kMinimumPerThread: below this many items per thread the hand-off costs more than it
// saves (a 4-follower scene would pay it every step); the result is the same either way.

// Block k of [0, n) split into `parts` near-equal contiguous blocks.
std::int64_t block_start(std::int64_t n, int parts, int k) {
  return n * k / parts;
}

}  // namespace

ThreadPool::ThreadPool(int threads) : count_(std::max(1, threads)) {
  workers_.reserve(count_ - 1);
  for (int k = 1; k < count_; ++k) workers_.emplace_back([this, k] { worker(k); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int ThreadPool::hardware_threads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ThreadPool::resolve(int requested) {
  if (requested >= 1) return requested;
  return hardware_threads();
}

int ThreadPool::useful_threads(int requested, std::int64_t items) {
  const std::int64_t by_items = std::max<std::int64_t>(1, items / kMinimumPerThread);
  return static_cast<int>(std::min<std::int64_t>(
      {static_cast<std::int64_t>(resolve(requested)), by_items, hardware_threads()}));
}

void ThreadPool::parallel_for(std::int64_t n,
                              const std::function<void(std::int64_t, std::int64_t)>& fn,
                              std::int64_t minimum_per_thread) {
  const int parts = threads();
  if (parts == 1 || n < parts * minimum_per_thread) {
    if (n > 0) fn(0, n);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    job_ = &fn;
    n_ = n;
    pending_ = parts - 1;
    ++generation_;
  }
  start_.notify_all();
  fn(0, block_start(n, parts, 1));
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
}

void ThreadPool::worker(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(std::int64_t, std::int64_t)>* job = nullptr;
    std::int64_t n = 0;
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
      n = n_;
    }
    const int parts = threads();
    (*job)(block_start(n, parts, index), block_start(n, parts, index + 1));
    bool last = false;
    {
      std::lock_guard lock(mutex_);
      last = --pending_ == 0;
    }
    if (last) done_.notify_one();
  }
}

}  // namespace ptnsb
