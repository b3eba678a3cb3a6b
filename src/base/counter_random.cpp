#include "ptnsb/base/counter_random.hpp"

#include <Random123/philox.h>

namespace ptnsb {

std::array<std::uint32_t, 4> counter_random_words(std::uint64_t seed, std::uint64_t step,
                                                  std::uint32_t index, RandomStream stream,
                                                  std::uint32_t lane) {
  using Philox = r123::Philox4x32;
  const Philox::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const Philox::ctr_type counter = {{static_cast<std::uint32_t>(step),
                                     static_cast<std::uint32_t>(step >> 32), index,
                                     static_cast<std::uint32_t>(stream) << 16 | (lane & 0xffffu)}};
  const Philox::ctr_type words = Philox()(counter, key);
  return {words[0], words[1], words[2], words[3]};
}

std::array<double, 2> counter_uniform(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                                      RandomStream stream, std::uint32_t lane) {
  const std::array<std::uint32_t, 4> w = counter_random_words(seed, step, index, stream, lane);
  // 53 bits of each pair of words, scaled by 2^-53: exactly representable, in [0, 1).
  constexpr double scale = 1.0 / 9007199254740992.0;
  const auto bits = [](std::uint32_t high, std::uint32_t low) {
    return (static_cast<std::uint64_t>(high) << 21) ^ (static_cast<std::uint64_t>(low) >> 11);
  };
  return {static_cast<double>(bits(w[0], w[1]) & ((1ull << 53) - 1)) * scale,
          static_cast<double>(bits(w[2], w[3]) & ((1ull << 53) - 1)) * scale};
}

std::array<double, 2> counter_unit_disc(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                                        RandomStream stream) {
  // A word w as (w + 1/2) 2^-31 - 1: exact, symmetric about 0 and never 0 or +-1.
  constexpr double scale = 1.0 / 2147483648.0;
  const auto coordinate = [](std::uint32_t w) {
    return (static_cast<double>(w) + 0.5) * scale - 1;
  };
  for (std::uint32_t lane = 0; lane <= 0xffffu; ++lane) {
    const std::array<std::uint32_t, 4> w = counter_random_words(seed, step, index, stream, lane);
    for (int pair = 0; pair < 2; ++pair) {
      const double x = coordinate(w[2 * pair]), y = coordinate(w[2 * pair + 1]);
      if (x * x + y * y < 1) return {x, y};
    }
  }
  return {0.5, 0};  // 2^17 misses in a row, each of chance 1 - pi/4: never in practice
}

}  // namespace ptnsb
