#pragma once
/// Counter-based random numbers: every value is a pure function of a seed and a counter (Philox
/// 4x32-10; Salmon, Moraes, Dror and Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC
/// 2011), so a run's random values never depend on the order they are drawn in or on the thread
/// count, and a seed reproduces them. The counter names what a value is for: the step, the edge
/// or follower, and a stream (which random quantity), so two quantities never share a value.
#include <array>
#include <cstdint>
#include <span>

namespace ptnsb {

/// Which random quantity a value is for; one stream each, so that turning one imperfection on
/// changes no other's values.
enum class RandomStream : std::uint32_t {
  message_loss = 1,        ///< whether a message is lost (Bernoulli, or a Gilbert-Elliott state's)
  message_delay = 2,       ///< a message's delay, in steps
  loss_state = 3,          ///< a Gilbert-Elliott chain's transition
  position_noise = 4,      ///< a measurement's error of a neighbour's or obstacle's position
  localisation_noise = 5,  ///< a follower's error of its own position
  actuation_noise = 6,     ///< a body's velocity error
  liveness_loss = 7,       ///< whether a liveness broadcast is lost (safety/liveness_messages.hpp)
  liveness_delay = 8,      ///< a liveness broadcast's delay, in steps
};

/// Four independent 32-bit words for (seed; step, index, stream, lane).
std::array<std::uint32_t, 4> counter_random_words(std::uint64_t seed, std::uint64_t step,
                                                  std::uint32_t index, RandomStream stream,
                                                  std::uint32_t lane = 0);

/// Two independent uniform numbers in [0, 1), 53 bits each, for (seed; step, index, stream,
/// lane).
std::array<double, 2> counter_uniform(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                                      RandomStream stream, std::uint32_t lane = 0);

/// A point uniform in the open unit disc, never its centre, for (seed; step, index, stream): by
/// rejection from the square (-1, 1)^2, two candidates of 32-bit coordinates per four words, the
/// next lanes only when both miss (about 1 point in 22). No sine, cosine or square root: the
/// direction and s = x^2 + y^2 (uniform in (0, 1), independent of the direction) are what a disc
/// noise's radius is made from.
std::array<double, 2> counter_unit_disc(std::uint64_t seed, std::uint64_t step, std::uint32_t index,
                                        RandomStream stream);

/// counter_unit_disc() of the indices first, first + 1, ..., first + out.size() - 1: the same
/// points, bit for bit, with the first block of words of sixteen indices made in one pass where
/// the processor has AVX2 and the disc's test made without a branch (a loop over every follower
/// draws them).
void counter_unit_discs(std::uint64_t seed, std::uint64_t step, std::uint32_t first,
                        RandomStream stream, std::span<std::array<double, 2>> out);

/// counter_uniform(seed, step, indices[j], stream)[0] into out[j] for every j (out as long as
/// indices): the same numbers, bit for bit, sixteen counters a pass where the processor has AVX2
/// (a step's messages, one stream at a time).
void counter_first_uniforms(std::uint64_t seed, std::uint64_t step, RandomStream stream,
                            std::span<const std::uint32_t> indices, std::span<double> out);

}  // namespace ptnsb
