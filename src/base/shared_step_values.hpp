#pragma once
// Values that every world of one Model has at one step, computed once for all of them.
#include <array>
#include <atomic>
#include <cstddef>
#include <memory>

namespace ptnsb {

// One record of up to four numbers per step k in [0, steps]: the first world to reach step k
// computes the record and publishes it, the worlds after it read it. Only for values that are a
// pure function of the Model and k (a Batch's worlds that share a Model: the prescribed gains of
// the step, u_L(t_k), w(t_k)): a world then reads exactly the bits it would have computed. Any
// number of threads may call get() at once.
class SharedStepValues {
 public:
  using Values = std::array<double, 4>;

  /// Most steps a table is made for: a record is 33 bytes, so a Model of 2^18 steps shares two
  /// tables of 8.7 MB; a longer run (up to 1e9 steps, docs/bounds.md) computes its own values.
  static constexpr long kMaxSteps = 1L << 18;
  /// The bytes of a table of `steps` steps.
  static constexpr double bytes(long steps) {
    return (static_cast<double>(steps) + 1) * (sizeof(Values) + 1);
  }

  explicit SharedStepValues(long steps)
      : size_(steps < 0 ? 0 : static_cast<std::size_t>(steps) + 1),
        state_(std::make_unique<std::atomic<unsigned char>[]>(size_)),
        values_(std::make_unique<Values[]>(size_)) {}

  // Step k's record: the published one, or compute()'s (published if no other thread is
  // publishing it). A step outside [0, steps] is computed and not kept.
  template <class Compute>
  Values get(long k, Compute&& compute) {
    if (k < 0 || static_cast<std::size_t>(k) >= size_) return compute();
    std::atomic<unsigned char>& state = state_[static_cast<std::size_t>(k)];
    if (state.load(std::memory_order_acquire) == kReady)
      return values_[static_cast<std::size_t>(k)];
    const Values values = compute();
    unsigned char expected = kEmpty;
    if (state.compare_exchange_strong(expected, kWriting, std::memory_order_acq_rel)) {
      values_[static_cast<std::size_t>(k)] = values;
      state.store(kReady, std::memory_order_release);
    }
    return values;
  }

 private:
  static constexpr unsigned char kEmpty = 0, kWriting = 1, kReady = 2;
  std::size_t size_;
  std::unique_ptr<std::atomic<unsigned char>[]> state_;  // value-initialised: all kEmpty
  std::unique_ptr<Values[]> values_;
};

}  // namespace ptnsb
