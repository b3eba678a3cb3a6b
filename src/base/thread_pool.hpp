#pragma once
/// A small persistent pool of threads for the controller's per-follower loops.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ptnsb {

/// Runs `fn(begin, end)` over a static split of [0, n) into `threads()` contiguous blocks, one per
/// thread, the calling thread taking block 0; returns when every block is done. The split depends
/// only on n and the thread count, and the controller's loop bodies read one snapshot and write
/// only their own output slot, so the result is the same, bit for bit, for any number of threads.
/// Workers sleep on a condition variable between calls (no spinning on a shared machine).
class ThreadPool {
 public:
  /// `threads` >= 1; 1 runs everything on the calling thread and starts no thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return count_; }
  /// Calls of parallel_for that were handed to the workers (not run inline because n was small).
  std::uint64_t dispatches() const { return generation_; }

  /// Calls fn(begin, end) for each block of [0, n); not reentrant.
  void parallel_for(std::int64_t n, const std::function<void(std::int64_t, std::int64_t)>& fn) {
    parallel_for(n, fn, kMinimumPerThread);
  }
  /// The same, run on the calling thread alone below `minimum_per_thread` items per thread: a
  /// batch's worlds (runner/batch.hpp) are items heavy enough to hand out one each.
  void parallel_for(std::int64_t n, const std::function<void(std::int64_t, std::int64_t)>& fn,
                    std::int64_t minimum_per_thread);

  /// Threads to use for `requested`: requested itself if >= 1, else the hardware concurrency.
  static int resolve(int requested);

  /// Threads that can do work on `items` items: resolve(requested), capped at max(1, items / 512)
  /// (parallel_for runs inline below 512 items per thread) and at hardware_threads(). A pool
  /// of this many threads starts no worker that would only sleep.
  static int useful_threads(int requested, std::int64_t items);

  /// std::thread::hardware_concurrency(), or 1 where it is unknown (0).
  static int hardware_threads();

  /// Items per thread below which parallel_for runs on the calling thread alone.
  static constexpr std::int64_t kMinimumPerThread = 512;

 private:
  void worker(int index);
  int count_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::int64_t, std::int64_t)>* job_ = nullptr;
  std::int64_t n_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

/// Runs fn(begin, end) over [0, n): on `pool`'s threads, or as the one block [0, n) on the caller
/// when there is no pool (the result is the same either way, see ThreadPool).
template <class Fn>
void for_each_follower(ThreadPool* pool, std::int64_t n, Fn&& fn) {
  if (pool != nullptr) {
    pool->parallel_for(n, fn);
  } else {
    fn(std::int64_t{0}, n);
  }
}

}  // namespace ptnsb
