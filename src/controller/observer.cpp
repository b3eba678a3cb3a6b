#include "ptnsb/controller/observer.hpp"

#include <cmath>

#include "ptnsb/controller/scale.hpp"
#include "ptnsb/controller/switching.hpp"

namespace ptnsb {

namespace {

// m_i and w_i, with `neighbour(slot, sender)` giving the value follower i holds of a neighbour:
// one sum for both sources, so that a network that delivers at once gives the same bits.
template <class Neighbour>
ReceivedMean weighted_mean(const Graph& g, const Vec2& leader_position, int i,
                           Neighbour&& neighbour) {
  ReceivedMean r;
  Vec2 sum = g.leader_weight(i) * leader_position;
  const std::int64_t first = g.first_slot(i);
  for (auto* n = g.neighbours_begin(i); n != g.neighbours_end(i); ++n) {
    sum += n->weight * neighbour(first + (n - g.neighbours_begin(i)), n->sender);
  }
  r.weight = g.in_weight(i);
  if (r.weight > 0) r.mean = sum / r.weight;
  return r;
}

Vec2 observer_step_from(const Model& model, const ReceivedMean& received, const Vec2& estimate,
                        double unit_decay) {
  const Parameters& p = model.params;
  if (received.weight <= 0) return estimate;  // receives nothing: Assumption 1 fails, reported
  // zeta_i = w_i (phat_i - m_i): the linear part of (5) is e' = -alpha w_i (c + mu_1) e, whose
  // decay over the step is unit_decay^w_i.
  const double decay = received.weight == 1.0 ? unit_decay : std::pow(unit_decay, received.weight);
  const Vec2 deviation = estimate - received.mean;  // zeta_i / w_i
  Vec2 next = received.mean + decay * deviation;
  const double dt_gamma = model.dt * p.gamma;
  for (int k = 0; k < 2; ++k) {
    next[k] -= dt_gamma * switching(p.sign_mode, deviation[k], decay * deviation[k], dt_gamma,
                                    p.boundary_layer);
  }
  return next;
}

}  // namespace

ReceivedMean received_mean(const Model& model, const std::vector<Vec2>& estimates,
                           const Vec2& leader_position, int i) {
  return weighted_mean(model.graph, leader_position, i,
                       [&](std::int64_t, int sender) -> const Vec2& { return estimates[sender]; });
}

ReceivedMean received_mean(const Model& model, const State& state, int i) {
  if (state.heard.empty()) return received_mean(model, state.estimate, state.leader_position, i);
  const int leader_link = model.network.leader_link[i];
  // No leader link: b_i = 0 multiplies the snapshot's p_L, as without a network (same bits).
  const Vec2& leader = leader_link < 0 ? state.leader_position : state.heard[leader_link];
  return weighted_mean(model.graph, leader, i, [&](std::int64_t slot, int) -> const Vec2& {
    return state.heard[static_cast<std::size_t>(slot)];
  });
}

double observer_unit_decay(const Parameters& p, double t, double dt) {
  return PrescribedGain{p.alpha * p.c, p.alpha, 1}.decay(p, t, dt);
}

Vec2 observer_step_with_decay(const Model& model, const std::vector<Vec2>& estimates,
                              const Vec2& leader_position, int i, double unit_decay) {
  return observer_step_from(model, received_mean(model, estimates, leader_position, i),
                            estimates[i], unit_decay);
}

Vec2 observer_step_with_decay(const Model& model, const State& state, int i, double unit_decay) {
  return observer_step_from(model, received_mean(model, state, i), state.estimate[i], unit_decay);
}

}  // namespace ptnsb
