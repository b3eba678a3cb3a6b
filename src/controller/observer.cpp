#include "ptnsb/controller/observer.hpp"

#include <cmath>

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

double observer_unit_decay(const Parameters& p, double t, double dt) {
  return PrescribedGain{p.alpha * p.c, p.alpha, 1}.decay(p, t, dt);
}

Vec2 observer_step_with_decay(const Model& model, const std::vector<Vec2>& estimates,
                              const Vec2& leader_position, int i, double unit_decay) {
  const Parameters& p = model.params;
  const ReceivedMean received = received_mean(model, estimates, leader_position, i);
  const Vec2& estimate = estimates[i];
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

}  // namespace ptnsb
