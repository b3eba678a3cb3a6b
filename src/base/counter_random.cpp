#include "ptnsb/base/counter_random.hpp"

#include <Random123/philox.h>

#include <algorithm>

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
// Philox4x32-10 of `Chains` x 4 counters in place, as Random123's philox4x32 makes each: x[q][c]
// holds word q of four counters, one in each 64-bit lane, so that one _mm256_mul_epu32 gives the
// four 32 x 32 -> 64-bit products of a round's multiplier; the chains are independent, so their
// rounds overlap where one chain alone waits on its multiplies.
template <int Chains>
__attribute__((target("avx2"), always_inline)) inline void philox_avx2(std::uint32_t k0,
                                                                       std::uint32_t k1,
                                                                       __m256i (&x)[4][Chains]) {
  const __m256i low = _mm256_set1_epi64x(0xffffffffLL);
  const __m256i m0 = _mm256_set1_epi64x(PHILOX_M4x32_0), m1 = _mm256_set1_epi64x(PHILOX_M4x32_1);
  // The key in vector registers, bumped there (32-bit sums in the low words, whose high words
  // stay 0), so no round waits on a scalar's broadcast.
  __m256i key0 = _mm256_set1_epi64x(k0), key1 = _mm256_set1_epi64x(k1);
  const __m256i bump0 = _mm256_set1_epi64x(PHILOX_W32_0), bump1 = _mm256_set1_epi64x(PHILOX_W32_1);
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {  // the key's bump before every round but the first
      key0 = _mm256_add_epi32(key0, bump0);
      key1 = _mm256_add_epi32(key1, bump1);
    }
    for (int c = 0; c < Chains; ++c) {
      const __m256i p0 = _mm256_mul_epu32(m0, x[0][c]), p1 = _mm256_mul_epu32(m1, x[2][c]);
      // The key's exclusive-or first, while the products are made: the rounds' chain is then a
      // multiply, a shift and one exclusive-or.
      x[0][c] = _mm256_xor_si256(_mm256_srli_epi64(p1, 32), _mm256_xor_si256(x[1][c], key0));
      x[2][c] = _mm256_xor_si256(_mm256_srli_epi64(p0, 32), _mm256_xor_si256(x[3][c], key1));
      x[1][c] = _mm256_and_si256(p1, low);
      x[3][c] = _mm256_and_si256(p0, low);
    }
  }
}

// Pairs (a[j], b[j]) of four lanes stored as out[2 j], out[2 j + 1].
__attribute__((target("avx2"), always_inline)) inline void store_pairs(__m256d a, __m256d b,
                                                                       double* out) {
  const __m256d lo = _mm256_unpacklo_pd(a, b), hi = _mm256_unpackhi_pd(a, b);
  _mm256_storeu_pd(out, _mm256_permute2f128_pd(lo, hi, 0x20));
  _mm256_storeu_pd(out + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
}

// counter_uniform()'s first number of the words high and low of four counters, as a double:
// its 53-bit integer's two halves converted exactly and summed (below 2^53, so exactly), then
// scaled by 2^-53 (exactly).
__attribute__((target("avx2"), always_inline)) inline __m256d first_uniforms(__m256i high,
                                                                             __m256i low) {
  const __m256i bits =
      _mm256_and_si256(_mm256_xor_si256(_mm256_slli_epi64(high, 21), _mm256_srli_epi64(low, 11)),
                       _mm256_set1_epi64x((1LL << 53) - 1));
  const __m256i exponent = _mm256_set1_epi64x(0x4330000000000000LL);
  const __m256d two52 = _mm256_set1_pd(4503599627370496.0);
  const __m256d upper = _mm256_sub_pd(
      _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(bits, 32), exponent)), two52);
  const __m256d lower =
      _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(
                        _mm256_and_si256(bits, _mm256_set1_epi64x(0xffffffffLL)), exponent)),
                    two52);
  return _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(upper, _mm256_set1_pd(4294967296.0)), lower),
                       _mm256_set1_pd(1.0 / 9007199254740992.0));
}

// Counters made per pass of counter_first_uniforms(): four chains of four.
constexpr int kUniformChains = 4;
constexpr std::size_t kUniformBlock = 4 * kUniformChains;

// counter_uniform(seed, step, index[j], stream)[0] for j < kUniformBlock, into out.
__attribute__((target("avx2"))) void first_uniform_block_avx2(std::uint32_t k0, std::uint32_t k1,
                                                              std::uint32_t c0, std::uint32_t c1,
                                                              const std::uint32_t* index,
                                                              std::uint32_t c3, double* out) {
  __m256i x[4][kUniformChains];
  for (int c = 0; c < kUniformChains; ++c) {
    x[0][c] = _mm256_set1_epi64x(c0);
    x[1][c] = _mm256_set1_epi64x(c1);
    x[2][c] =
        _mm256_cvtepu32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(index + 4 * c)));
    x[3][c] = _mm256_set1_epi64x(c3);
  }
  philox_avx2<kUniformChains>(k0, k1, x);
  for (int c = 0; c < kUniformChains; ++c) {
    _mm256_storeu_pd(out + 4 * c, first_uniforms(x[0][c], x[1][c]));
  }
}

// A 64-bit lane's 32-bit word as a double, exactly: 2^52 + w read from the bits, less 2^52.
__attribute__((target("avx2"), always_inline)) inline __m256d word_to_double(__m256i w) {
  const __m256i exponent = _mm256_set1_epi64x(0x4330000000000000LL);
  return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(w, exponent)),
                       _mm256_set1_pd(4503599627370496.0));
}

// disc_coordinate() of four words: the same operations in the same order, so the same bits.
__attribute__((target("avx2"), always_inline)) inline __m256d disc_coordinates(__m256i w) {
  return _mm256_sub_pd(_mm256_mul_pd(_mm256_add_pd(word_to_double(w), _mm256_set1_pd(0.5)),
                                     _mm256_set1_pd(1.0 / 2147483648.0)),
                       _mm256_set1_pd(1.0));
}

// Counters made per pass of counter_unit_discs(): four chains of four.
constexpr int kDiscChains = 4;
constexpr std::size_t kDiscBlock = 4 * kDiscChains;

// unit_disc_candidate() of lane 0 of the counters (c0, c1, first + j, c3), j < kDiscBlock, into
// points[j] (x then y, kDiscBlock pairs); bit j of the result is set where both candidates missed.
__attribute__((target("avx2"))) unsigned unit_disc_block_avx2(std::uint32_t k0, std::uint32_t k1,
                                                              std::uint32_t c0, std::uint32_t c1,
                                                              std::uint32_t first, std::uint32_t c3,
                                                              double* points) {
  __m256i x[4][kDiscChains];
  for (int c = 0; c < kDiscChains; ++c) {
    const auto base = first + static_cast<std::uint32_t>(4 * c);
    x[0][c] = _mm256_set1_epi64x(c0);
    x[1][c] = _mm256_set1_epi64x(c1);
    x[2][c] = _mm256_setr_epi64x(base, static_cast<std::uint32_t>(base + 1),
                                 static_cast<std::uint32_t>(base + 2),
                                 static_cast<std::uint32_t>(base + 3));
    x[3][c] = _mm256_set1_epi64x(c3);
  }
  philox_avx2<kDiscChains>(k0, k1, x);
  unsigned missed = 0;
  const __m256d one = _mm256_set1_pd(1.0);
  for (int c = 0; c < kDiscChains; ++c) {
    const __m256d x0 = disc_coordinates(x[0][c]), y0 = disc_coordinates(x[1][c]);
    const __m256d x1 = disc_coordinates(x[2][c]), y1 = disc_coordinates(x[3][c]);
    const __m256d in0 =
        _mm256_cmp_pd(_mm256_add_pd(_mm256_mul_pd(x0, x0), _mm256_mul_pd(y0, y0)), one, _CMP_LT_OQ);
    const __m256d in1 =
        _mm256_cmp_pd(_mm256_add_pd(_mm256_mul_pd(x1, x1), _mm256_mul_pd(y1, y1)), one, _CMP_LT_OQ);
    // The first candidate where it is inside, else the second (where both miss, the caller's).
    const __m256d px = _mm256_blendv_pd(x1, x0, in0), py = _mm256_blendv_pd(y1, y0, in0);
    missed |= static_cast<unsigned>(_mm256_movemask_pd(_mm256_or_pd(in0, in1)) ^ 0xf) << (4 * c);
    store_pairs(px, py, points + 8 * c);
  }
  return missed;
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

void counter_unit_discs(std::uint64_t seed, std::uint64_t step, std::uint32_t first,
                        RandomStream stream, std::span<std::array<double, 2>> out) {
#if defined(__x86_64__)
  if (has_avx2()) {
    const auto k0 = static_cast<std::uint32_t>(seed), k1 = static_cast<std::uint32_t>(seed >> 32);
    const auto c0 = static_cast<std::uint32_t>(step), c1 = static_cast<std::uint32_t>(step >> 32);
    const std::uint32_t c3 = static_cast<std::uint32_t>(stream) << 16;
    alignas(32) std::array<std::array<double, 2>, kDiscBlock> last;
    for (std::size_t i = 0; i < out.size(); i += kDiscBlock) {
      const std::size_t count = std::min(kDiscBlock, out.size() - i);
      // A whole block straight into `out`, the last part-block through `last`.
      std::array<double, 2>* points = count == kDiscBlock ? out.data() + i : last.data();
      const auto index = first + static_cast<std::uint32_t>(i);
      unsigned missed = unit_disc_block_avx2(k0, k1, c0, c1, index, c3, points->data());
      // Both of lane 0's candidates missed (about 1 in 22): the next lanes one by one.
      for (; missed != 0; missed &= missed - 1) {
        const auto j = static_cast<std::size_t>(__builtin_ctz(missed));
        points[j] = counter_unit_disc(seed, step, index + static_cast<std::uint32_t>(j), stream);
      }
      if (count < kDiscBlock) std::copy_n(last.begin(), count, out.begin() + i);
    }
    return;
  }
#endif
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = counter_unit_disc(seed, step, first + static_cast<std::uint32_t>(i), stream);
  }
}

void counter_first_uniforms(std::uint64_t seed, std::uint64_t step, RandomStream stream,
                            std::span<const std::uint32_t> indices, std::span<double> out) {
#if defined(__x86_64__)
  if (has_avx2()) {
    const auto k0 = static_cast<std::uint32_t>(seed), k1 = static_cast<std::uint32_t>(seed >> 32);
    const auto c0 = static_cast<std::uint32_t>(step), c1 = static_cast<std::uint32_t>(step >> 32);
    const std::uint32_t c3 = static_cast<std::uint32_t>(stream) << 16;
    std::size_t i = 0;
    for (; i + kUniformBlock <= indices.size(); i += kUniformBlock) {
      first_uniform_block_avx2(k0, k1, c0, c1, indices.data() + i, c3, out.data() + i);
    }
    if (i < indices.size()) {  // the last part-block, its missing indices 0
      const std::size_t count = indices.size() - i;
      std::array<std::uint32_t, kUniformBlock> last_indices{};
      std::array<double, kUniformBlock> last;
      std::copy_n(indices.begin() + static_cast<std::ptrdiff_t>(i), count, last_indices.begin());
      first_uniform_block_avx2(k0, k1, c0, c1, last_indices.data(), c3, last.data());
      std::copy_n(last.begin(), count, out.begin() + static_cast<std::ptrdiff_t>(i));
    }
    return;
  }
#endif
  for (std::size_t i = 0; i < indices.size(); ++i) {
    out[i] = counter_uniform(seed, step, indices[i], stream)[0];
  }
}

}  // namespace ptnsb
