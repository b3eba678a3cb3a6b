#include "ptnsb/base/counter_random.hpp"

#include <Random123/philox.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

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

namespace {

// A word w as (w + 1/2) 2^-31 - 1: exact, symmetric about 0 and never 0 or +-1.
double disc_coordinate(std::uint32_t w) {
  constexpr double scale = 1.0 / 2147483648.0;
  return (static_cast<double>(w) + 0.5) * scale - 1;
}

// The first of the two candidates in `w` inside the unit disc; false when both miss.
bool unit_disc_candidate(const std::array<std::uint32_t, 4>& w, std::array<double, 2>& point) {
  for (int pair = 0; pair < 2; ++pair) {
    const double x = disc_coordinate(w[2 * pair]), y = disc_coordinate(w[2 * pair + 1]);
    if (x * x + y * y < 1) {
      point = {x, y};
      return true;
    }
  }
  return false;
}

#if defined(__x86_64__)
// Philox4x32-10 of the four counters (c0, c1, first + j, c3), j = 0..3, as Random123's
// philox4x32 makes each: every word of the four counters in a 64-bit lane, so that one
// _mm256_mul_epu32 gives the four 32 x 32 -> 64-bit products of a round's multiplier.
__attribute__((target("avx2"))) void philox4x32_four(
    std::uint32_t k0, std::uint32_t k1, std::uint32_t c0, std::uint32_t c1, std::uint32_t first,
    std::uint32_t c3, std::array<std::array<std::uint32_t, 4>, 4>& out) {
  const __m256i low = _mm256_set1_epi64x(0xffffffffLL);
  const __m256i m0 = _mm256_set1_epi64x(PHILOX_M4x32_0), m1 = _mm256_set1_epi64x(PHILOX_M4x32_1);
  __m256i x0 = _mm256_set1_epi64x(c0), x1 = _mm256_set1_epi64x(c1), x3 = _mm256_set1_epi64x(c3);
  __m256i x2 = _mm256_setr_epi64x(first, static_cast<std::uint32_t>(first + 1),
                                  static_cast<std::uint32_t>(first + 2),
                                  static_cast<std::uint32_t>(first + 3));
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {  // the key's bump before every round but the first
      k0 += PHILOX_W32_0;
      k1 += PHILOX_W32_1;
    }
    const __m256i p0 = _mm256_mul_epu32(m0, x0), p1 = _mm256_mul_epu32(m1, x2);
    const __m256i y0 =
        _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p1, 32), x1), _mm256_set1_epi64x(k0));
    const __m256i y2 =
        _mm256_xor_si256(_mm256_xor_si256(_mm256_srli_epi64(p0, 32), x3), _mm256_set1_epi64x(k1));
    x1 = _mm256_and_si256(p1, low);
    x3 = _mm256_and_si256(p0, low);
    x0 = y0;
    x2 = y2;
  }
  alignas(32) std::uint64_t words[4][4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(words[0]), x0);
  _mm256_store_si256(reinterpret_cast<__m256i*>(words[1]), x1);
  _mm256_store_si256(reinterpret_cast<__m256i*>(words[2]), x2);
  _mm256_store_si256(reinterpret_cast<__m256i*>(words[3]), x3);
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t q = 0; q < 4; ++q) out[j][q] = static_cast<std::uint32_t>(words[q][j]);
  }
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

}  // namespace

std::array<double, 2> counter_unit_disc(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                                        RandomStream stream) {
  std::array<double, 2> point{};
  for (std::uint32_t lane = 0; lane <= 0xffffu; ++lane) {
    if (unit_disc_candidate(counter_random_words(seed, step, index, stream, lane), point)) {
      return point;
    }
  }
  return {0.5, 0};  // 2^17 misses in a row, each of chance 1 - pi/4: never in practice
}

std::array<std::array<double, 2>, 4> counter_unit_disc4(std::uint64_t seed, std::uint64_t step,
                                                        std::uint32_t first, RandomStream stream) {
  std::array<std::array<double, 2>, 4> points{};
#if defined(__x86_64__)
  if (has_avx2()) {
    std::array<std::array<std::uint32_t, 4>, 4> words;
    philox4x32_four(static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(step >> 32), first,
                    static_cast<std::uint32_t>(stream) << 16, words);
    for (std::size_t j = 0; j < 4; ++j) {
      // Both of lane 0's candidates missed (about 1 in 22): the next lanes one by one.
      if (!unit_disc_candidate(words[j], points[j])) {
        points[j] = counter_unit_disc(seed, step, first + static_cast<std::uint32_t>(j), stream);
      }
    }
    return points;
  }
#endif
  for (std::size_t j = 0; j < 4; ++j) {
    points[j] = counter_unit_disc(seed, step, first + static_cast<std::uint32_t>(j), stream);
  }
  return points;
}

}  // namespace ptnsb
