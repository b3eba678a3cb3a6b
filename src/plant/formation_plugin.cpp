#include "ptnsb/plant/formation_plugin.hpp"

#include <box2d/b2_circle_shape.h>
#include <box2d/b2_common.h>
#include <box2d/b2_fixture.h>

#include <cmath>
#include <stdexcept>

#include "ptnsb/plant/contact_listener.hpp"

namespace ptnsb {

static_assert(kMaxTranslationPerStep == b2_maxTranslation,
              "kMaxTranslationPerStep must state Box2D's b2_maxTranslation");

namespace {

double circle_radius(const b2Body* body, std::size_t i) {
  const b2Fixture* fixture = body->GetFixtureList();
  if (fixture == nullptr || fixture->GetType() != b2Shape::e_circle) {
    throw std::invalid_argument("FormationDef.bodies[" + std::to_string(i) +
                                "]: expected a body whose first fixture is a b2CircleShape");
  }
  return fixture->GetShape()->m_radius;
}

Model model_from_def(const FormationDef& def) {
  const std::size_t n = def.bodies.size();
  if (n == 0) throw std::invalid_argument("FormationDef.bodies: expected at least one body");
  if (def.offsets.size() != n) {
    throw std::invalid_argument("FormationDef.offsets: expected one offset per body (" +
                                std::to_string(n) + "), got " + std::to_string(def.offsets.size()));
  }
  if (!def.initial_estimates.empty() && def.initial_estimates.size() != n) {
    throw std::invalid_argument("FormationDef.initial_estimates: expected none or one per body");
  }
  if (!(def.dt > 0)) throw std::invalid_argument("FormationDef.dt: expected > 0");
  // The scene loader checks these per key with a line number; a program filling Parameters by
  // hand gets the same bounds here (a zero boundary layer, say, would make sign() 0/0).
  const Parameters& q = def.params;
  for (auto [name, value] :
       {std::pair{"T", q.T}, {"h", q.h}, {"R", q.R}, {"boundary_layer", q.boundary_layer}}) {
    if (!(value > 0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("FormationDef.params.") + name +
                                  ": expected a finite number > 0, got " + std::to_string(value));
    }
  }
  for (auto [name, value] : {std::pair{"alpha", q.alpha},
                             {"c", q.c},
                             {"gamma", q.gamma},
                             {"c_io", q.c_io},
                             {"k_io", q.k_io},
                             {"k_w", q.k_w},
                             {"c_if", q.c_if},
                             {"k_if", q.k_if},
                             {"t0", q.t0}}) {
    if (!std::isfinite(value) || (value < 0 && std::string(name) != "t0")) {
      throw std::invalid_argument(std::string("FormationDef.params.") + name +
                                  ": expected a finite number >= 0, got " + std::to_string(value));
    }
  }
  Model model;
  model.name = "plugin";
  model.source = "<FormationDef>";
  model.params = def.params;
  model.dt = def.dt;
  model.duration = 0;
  model.leader_start = def.leader_start;
  for (std::size_t i = 0; i < n; ++i) {
    if (def.bodies[i] == nullptr) {
      throw std::invalid_argument("FormationDef.bodies[" + std::to_string(i) + "] is null");
    }
    Follower f;
    f.name = i < def.names.size() ? def.names[i] : std::to_string(i + 1);
    const b2Vec2 p = def.bodies[i]->GetPosition();
    f.start = Vec2(p.x, p.y);
    f.offset = def.offsets[i];
    f.radius = circle_radius(def.bodies[i], i);
    if (!def.initial_estimates.empty()) f.initial_estimate = def.initial_estimates[i];
    model.followers.push_back(std::move(f));
  }
  for (std::size_t k = 0; k < def.edges.size(); ++k) {
    const Edge& e = def.edges[k];
    const int count = static_cast<int>(n);
    if (e.receiver < 0 || e.receiver >= count || e.sender < kLeader || e.sender >= count ||
        e.sender == e.receiver || !(e.weight > 0)) {
      throw std::invalid_argument("FormationDef.edges[" + std::to_string(k) +
                                  "]: expected sender in [-1, N), receiver in [0, N), "
                                  "sender != receiver, weight > 0");
    }
  }
  model.graph = Graph(static_cast<int>(n), def.edges);
  return model;
}

}  // namespace

FormationPlugin::FormationPlugin(const FormationDef& def)
    : FormationPlugin(model_from_def(def), def.bodies, def.threads) {}

FormationPlugin::FormationPlugin(Model model, std::vector<b2Body*> bodies, int threads)
    : model_(std::move(model)), bodies_(std::move(bodies)) {
  if (threads < 0) throw std::invalid_argument("FormationPlugin: expected threads >= 0");
  const int count = ThreadPool::useful_threads(threads, model_.follower_count());
  if (count > 1) workspace_.pool = std::make_shared<ThreadPool>(count);
  if (static_cast<int>(bodies_.size()) != model_.follower_count()) {
    throw std::invalid_argument("FormationPlugin: expected one body per follower");
  }
  state_ = State::initial(model_);
  commands_.resize(bodies_.size());
}

void FormationPlugin::read_positions() {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const b2Vec2 p = bodies_[i]->GetPosition();
    state_.position[i] = Vec2(p.x, p.y);
  }
}

std::span<const FollowerCommand> FormationPlugin::before_step(
    const Vec2& leader_position, std::span<const Vec2> extra_velocity) {
  if (!extra_velocity.empty() && extra_velocity.size() != bodies_.size()) {
    throw std::invalid_argument(
        "FormationPlugin::before_step: expected no extra velocity or one "
        "per body");
  }
  if (has_pending_) {
    // Second phase of the previous step: the estimates and latches it computed take effect now.
    commit_commands(commands_, state_);
    ++state_.step;
    state_.time = model_.time_at(state_.step);
  }
  read_positions();
  state_.leader_position = leader_position;
  compute_commands(model_, state_, workspace_, commands_);
  bool clipped = false;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Vec2 v = commands_[i].input;
    if (!extra_velocity.empty()) v += extra_velocity[i];
    const double displacement = v.norm() * model_.dt;
    max_step_displacement_ = std::max(max_step_displacement_, displacement);
    if (displacement > kMaxTranslationPerStep) clipped = true;
    bodies_[i]->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
  }
  if (clipped) ++clipped_steps_;
  has_pending_ = true;
  return commands_;
}

}  // namespace ptnsb
