// The batched and vector draws of base/counter_random.hpp against the scalar functions they
// stand for: the same bits for every counter, including the points found past lane 0.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ptnsb/base/counter_random.hpp"

using namespace ptnsb;

namespace {

constexpr std::array<RandomStream, 8> kEveryStream = {
    RandomStream::message_loss,   RandomStream::message_delay,      RandomStream::loss_state,
    RandomStream::position_noise, RandomStream::localisation_noise, RandomStream::actuation_noise,
    RandomStream::liveness_loss,  RandomStream::liveness_delay};

bool same_point(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(a)) == 0;
}

// Whether both candidates of lane 0's words miss the disc, so the point comes from a later lane.
bool lane_zero_misses(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                      RandomStream stream) {
  const std::array<std::uint32_t, 4> w = counter_random_words(seed, step, index, stream, 0);
  for (int pair = 0; pair < 2; ++pair) {
    const double x = (static_cast<double>(w[2 * pair]) + 0.5) / 2147483648.0 - 1;
    const double y = (static_cast<double>(w[2 * pair + 1]) + 0.5) / 2147483648.0 - 1;
    if (x * x + y * y < 1) return false;
  }
  return true;
}

}  // namespace

// Every length from 0 to 70 (whole blocks of sixteen, part blocks and a first index near the
// 32-bit wrap) and a long run, over every stream and a few seeds and steps.
TEST(CounterRandom, UnitDiscsAreTheScalarPointsBitForBit) {
  long compared = 0, past_lane_zero = 0;
  const std::array<std::uint64_t, 3> seeds = {1, 0x9e3779b97f4a7c15ull, 42};
  const std::array<std::uint64_t, 3> steps = {0, 17, (1ull << 32) + 5};
  const std::array<std::uint32_t, 3> firsts = {0, 1000, 0xfffffff0u};
  for (const std::uint64_t seed : seeds) {
    for (const std::uint64_t step : steps) {
      for (const RandomStream stream : kEveryStream) {
        for (const std::uint32_t first : firsts) {
          for (std::size_t n = 0; n <= 70; n += (n < 20 ? 1 : 7)) {
            std::vector<std::array<double, 2>> points(n);
            counter_unit_discs(seed, step, first, stream, points);
            for (std::size_t i = 0; i < n; ++i) {
              const auto index = first + static_cast<std::uint32_t>(i);
              ASSERT_TRUE(same_point(points[i], counter_unit_disc(seed, step, index, stream)))
                  << "seed " << seed << " step " << step << " first " << first << " n " << n
                  << " i " << i;
              ++compared;
              if (lane_zero_misses(seed, step, index, stream)) ++past_lane_zero;
            }
          }
        }
        std::vector<std::array<double, 2>> points(5000);
        counter_unit_discs(seed, step, 3, stream, points);
        for (std::size_t i = 0; i < points.size(); ++i) {
          const auto index = 3 + static_cast<std::uint32_t>(i);
          ASSERT_TRUE(same_point(points[i], counter_unit_disc(seed, step, index, stream))) << i;
          if (lane_zero_misses(seed, step, index, stream)) ++past_lane_zero;
        }
        compared += static_cast<long>(points.size());
      }
    }
  }
  // The rejection's fallback was taken (about 1 point in 22), many times.
  EXPECT_GT(past_lane_zero, compared / 40) << compared;
}

// Indices in any order (repeated, near the 32-bit wrap), every stream and lengths 0 to 70 (whole
// and part blocks of sixteen), against counter_uniform()'s first number of each.
TEST(CounterRandom, FirstUniformsAreTheScalarNumbersBitForBit) {
  std::uint32_t next = 12345;
  const auto pick = [&next] { return next = next * 1664525u + 1013904223u; };
  for (const std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{0x9e3779b97f4a7c15ull}}) {
    for (const std::uint64_t step :
         {std::uint64_t{0}, std::uint64_t{99}, std::uint64_t{(1ull << 33) + 1}}) {
      for (const RandomStream stream : kEveryStream) {
        for (std::size_t n = 0; n <= 70; ++n) {
          std::vector<std::uint32_t> indices(n);
          for (std::size_t j = 0; j < n; ++j) {
            indices[j] = j % 5 == 0 ? 0xffffffffu - static_cast<std::uint32_t>(j) : pick() % 3000;
          }
          std::vector<double> out(n);
          counter_first_uniforms(seed, step, stream, indices, out);
          for (std::size_t j = 0; j < n; ++j) {
            const double expected = counter_uniform(seed, step, indices[j], stream)[0];
            ASSERT_EQ(std::memcmp(&out[j], &expected, sizeof expected), 0)
                << "seed " << seed << " step " << step << " n " << n << " j " << j;
          }
        }
      }
    }
  }
}
