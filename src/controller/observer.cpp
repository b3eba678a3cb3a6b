#include "ptnsb/controller/observer.hpp"

#include "ptnsb/controller/scale.hpp"
#include "ptnsb/controller/switching.hpp"

namespace ptnsb {

ReceivedMean received_mean(const Model& model, const std::vector<Vec2>& estimates,
                           const Vec2& leader_position, int i) {
  const Graph& g = model.graph;
  ReceivedMean r;
  Vec2 sum = g.leader_weight(i) * leader_position;
  for (auto* n = g.neighbours_begin(i); n != g.neighbours_end(i); ++n) {
    sum += n->weight * estimates[n->sender];
  }
  r.weight = g.in_weight(i);
  if (r.weight > 0) r.mean = sum / r.weight;
  return r;
}

Vec2 observer_step(const Model& model, const std::vector<Vec2>& estimates,
                   const Vec2& leader_position, int i, double t) {
  const Parameters& p = model.params;
  const ReceivedMean received = received_mean(model, estimates, leader_position, i);
  const Vec2& estimate = estimates[i];
  if (received.weight <= 0) return estimate;  // receives nothing: Assumption 1 fails, reported
  // zeta_i = w_i (phat_i - m_i): the linear part of (5) is e' = -alpha w_i (c + mu_1) e.
  const PrescribedGain gain{p.alpha * received.weight * p.c, p.alpha * received.weight, 1};
  const double decay = gain.decay(p, t, model.dt);
  const Vec2 deviation = estimate - received.mean;  // zeta_i / w_i
  Vec2 next = received.mean + decay * deviation;
  const double dt_gamma = model.dt * p.gamma;
  for (int k = 0; k < 2; ++k) {
    next[k] -= dt_gamma * switching(p.sign_mode, deviation[k], decay * deviation[k], dt_gamma,
                                    p.boundary_layer);
  }
  return next;
}

}  // namespace ptnsb
