#pragma once
/// The ptnsb controller as a plug-in for any Box2D world.
///
/// A program that owns a b2World with circle bodies hands them to a FormationPlugin together with
/// offsets, a graph and parameters, and brackets each of its own World::Step(dt) calls:
///
///     ptnsb::FormationDef def;
///     def.bodies = {a, b, c};               // b2Body* with one b2CircleShape fixture each
///     def.offsets = {{1, 0}, {-1, 0}, {0, 1}};
///     def.edges = {{ptnsb::kLeader, 0}, {0, 1}, {1, 2}};
///     def.dt = 1.0 / 120;
///     ptnsb::FormationPlugin plugin(def);
///     for (...) {
///       plugin.before_step(leader_position);  // computes every command, sets the velocities
///       world.Step(def.dt, 8, 3);
///       plugin.after_step();                  // reads the bodies back, commits the step
///     }
///
/// It is a thin facade over the closed-loop Stepper (ptnsb/sim/stepper.hpp) on a Box2DPlant of the
/// user's bodies: before_step() is Stepper::prepare(), after_step() is Stepper::commit().
///
/// A program that links ptnsb's plant layer gets ptnsb's b2Timer, whose time reads 0
/// (src/plant/box2d_timer.cpp): that program's b2World::GetProfile() then reads 0 too.
#include <box2d/b2_body.h>

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {

/// What the plug-in needs to know about the user's bodies; radii and starts are read from Box2D.
struct FormationDef {
  std::vector<b2Body*> bodies;          ///< followers, each with a circle fixture
  std::vector<Vec2> offsets;            ///< delta_i, one per body
  std::vector<Edge> edges;              ///< communication graph; sender kLeader is the leader
  std::vector<Vec2> initial_estimates;  ///< phat_i(t0); empty means all zero
  std::vector<std::string> names;       ///< optional follower names for messages
  Parameters params;                    ///< gains of (3)-(8); robot, lookahead, ... for robots that
                                        ///< turn (their heading: the body's angle, docs/robots.md)
  double dt = 1e-3;                     ///< the step the world will be stepped with
  Vec2 leader_start{0, 0};
  /// Static convex obstacles (circles, segments, convex polygons: docs/obstacles.md), avoided by
  /// (6) and, with params.safety, the safety layer, as in a scene; checked like a scene's
  /// (`FormationDef.obstacles[k]`), a body starting inside one included.
  std::vector<Obstacle> obstacles;
  /// Also create them in the world, as one static body with a fixture per obstacle
  /// (obstacle_fixtures()). Off when the world already has its own bodies for them.
  bool create_obstacle_bodies = true;
  /// Threads for the controller's loop over followers (1: the calling thread only; 0: the hardware
  /// concurrency), capped by ThreadPool::useful_threads (hardware threads, followers / 512). The
  /// commands are bit-identical for any value; Box2D stays single-threaded.
  int threads = 1;
};

class FormationPlugin {
 public:
  /// Compiles the definition (compile()); throws std::invalid_argument (a ModelError) naming the
  /// FormationDef field at fault.
  explicit FormationPlugin(const FormationDef& def);
  // The stepper refers to the model and the plant held here: neither copied nor moved.
  FormationPlugin(const FormationPlugin&) = delete;
  FormationPlugin& operator=(const FormationPlugin&) = delete;

  /// Threads the controller's loop runs on.
  int threads() const { return stepper_->threads(); }

  /// Call right before World::Step(dt): computes every command from the state after the last
  /// after_step() (the bodies' positions then) with the leader at `leader_position`, and sets each
  /// body's linear velocity to u_i (+ `extra_velocity[i]`, e.g. a disturbance: none, or one per
  /// body). Throws std::logic_error if the previous before_step() had no after_step(), and
  /// std::invalid_argument for a non-finite leader position or extra velocity.
  std::span<const FollowerCommand> before_step(const Vec2& leader_position,
                                               std::span<const Vec2> extra_velocity = {});
  /// Call right after World::Step(dt): reads the bodies' positions, commits the step's observer
  /// estimates and latches, and advances the time by dt.
  void after_step();

  const Model& model() const { return model_; }
  /// The fixtures created for `obstacles` (create_obstacle_bodies), each with the index k of
  /// FormationDef::obstacles[k]: hand them to a ContactListener to count follower-obstacle
  /// contacts in the world's own listener. Empty when none were created.
  const std::vector<std::pair<b2Fixture*, int>>& obstacle_fixtures() const {
    return obstacle_fixtures_;
  }
  /// The state the next before_step() computes from (positions, estimates, latches, time).
  const State& state() const { return stepper_->state(); }
  std::span<const FollowerCommand> commands() const { return stepper_->commands(); }
  /// Steps whose commanded velocity times dt exceeded Box2D's b2_maxTranslation (Box2D clips
  /// such a move silently), and the largest such displacement.
  long clipped_steps() const { return stepper_->clipped_steps(); }
  double max_step_displacement() const { return stepper_->max_step_displacement(); }

 private:
  Model model_;
  Box2DPlant plant_;
  std::vector<std::pair<b2Fixture*, int>> obstacle_fixtures_;
  std::unique_ptr<Stepper> stepper_;
  bool stepping_ = false;
};

}  // namespace ptnsb
