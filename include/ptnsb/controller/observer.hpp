#pragma once
/// The distributed leader observer (5), sampled.
///
/// (5) as implemented (docs/paper-reading.md fixes the paper's sign):
///     phat_i' = -alpha (c + mu_1) zeta_i - gamma sign(zeta_i),
///     zeta_i  = sum_j a_ij (phat_i - phat_j) + b_i (phat_i - p_L) = w_i (phat_i - m_i),
/// where w_i = sum_j a_ij + b_i and m_i is the weighted mean of what follower i receives.
/// Over one step, with the received values held (every follower reads the same snapshot), the
/// linear part is integrated exactly: phat_i - m_i shrinks by the PrescribedGain decay with
/// c -> alpha w_i c and k -> alpha w_i. That is stable for every gain, reaches m_i exactly on the
/// step that reaches t0 + T, and needs no matrix solve.
#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

/// The weighted mean m_i of the estimates (and leader position) follower i receives, and w_i.
struct ReceivedMean {
  Vec2 mean{0, 0};
  double weight = 0;  ///< w_i = sum_j a_ij + b_i; 0 means follower i receives nothing
};

ReceivedMean received_mean(const Model& model, const std::vector<Vec2>& estimates,
                           const Vec2& leader_position, int i);
/// The same of what follower i holds in `state`: with a network (Model::network), the values last
/// delivered on its links (State::heard), else the snapshot's estimates and leader position.
ReceivedMean received_mean(const Model& model, const State& state, int i);

/// Decay over [t, t + dt] of the own-estimate error of a follower with in-weight w_i = 1. The
/// exponent of PrescribedGain::decay is linear in c and k, so in-weight w gives this to the power
/// w: one pow per step instead of one per follower.
double observer_unit_decay(const Parameters& p, double t, double dt);

/// phat_i at t + dt from the snapshot estimates at t, given observer_unit_decay(p, t, dt).
Vec2 observer_step_with_decay(const Model& model, const std::vector<Vec2>& estimates,
                              const Vec2& leader_position, int i, double unit_decay);
/// The same from what follower i holds in `state` (received_mean(model, state, i)) and its own
/// current estimate: a delay on what it receives never delays its own estimate, so the step stays
/// a convex combination of its inputs (docs/imperfect-information.md).
Vec2 observer_step_with_decay(const Model& model, const State& state, int i, double unit_decay);

}  // namespace ptnsb
