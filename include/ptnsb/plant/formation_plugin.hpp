#pragma once
/// The ptnsb controller as a plug-in for any Box2D world.
///
/// A program that owns a b2World with circle bodies hands them to a FormationPlugin together with
/// offsets, a graph and parameters, and calls before_step() right before each World::Step(dt):
///
///     ptnsb::FormationDef def;
///     def.bodies = {a, b, c};               // b2Body* with one b2CircleShape fixture each
///     def.offsets = {{1, 0}, {-1, 0}, {0, 1}};
///     def.edges = {{ptnsb::kLeader, 0}, {0, 1}, {1, 2}};
///     def.dt = 1.0 / 120;
///     ptnsb::FormationPlugin plugin(def);
///     for (...) { plugin.before_step(leader_position); world.Step(def.dt, 8, 3); }
///
/// before_step() reads every body's position (Box2D is the integrator), commits the previous step's
/// observer estimates, computes all commands from that one snapshot and sets each body's linear
/// velocity to u_i (+ an optional extra velocity per body, e.g. a disturbance).
#include <box2d/b2_body.h>

#include <span>
#include <string>
#include <vector>

#include "ptnsb/controller/controller.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// What the plug-in needs to know about the user's bodies; radii and starts are read from Box2D.
struct FormationDef {
  std::vector<b2Body*> bodies;          ///< followers, each with a circle fixture
  std::vector<Vec2> offsets;            ///< delta_i, one per body
  std::vector<Edge> edges;              ///< communication graph; sender kLeader is the leader
  std::vector<Vec2> initial_estimates;  ///< phat_i(t0); empty means all zero
  std::vector<std::string> names;       ///< optional follower names for messages
  Parameters params;                    ///< gains of (3)-(8)
  double dt = 1e-3;                     ///< the step the world will be stepped with
  Vec2 leader_start{0, 0};
  /// Threads for the controller's loop over followers (1: the calling thread only; 0: the hardware
  /// concurrency), capped by ThreadPool::useful_threads (hardware threads, followers / 512). The
  /// commands are bit-identical for any value; Box2D stays single-threaded.
  int threads = 1;
};

class FormationPlugin {
 public:
  /// Validates the definition; throws std::invalid_argument naming what is wrong.
  explicit FormationPlugin(const FormationDef& def);
  /// From a compiled scene: `bodies` are the followers of `model`, in order; `threads` as in
  /// FormationDef::threads.
  FormationPlugin(Model model, std::vector<b2Body*> bodies, int threads = 1);

  /// Threads the controller's loop runs on.
  int threads() const { return workspace_.pool ? workspace_.pool->threads() : 1; }

  /// Runs one controller step at the bodies' current positions; see the file comment.
  std::span<const FollowerCommand> before_step(const Vec2& leader_position,
                                               std::span<const Vec2> extra_velocity = {});

  const Model& model() const { return model_; }
  /// State at the last before_step(): positions read then, estimates used then.
  const State& state() const { return state_; }
  std::span<const FollowerCommand> commands() const { return commands_; }
  /// Steps whose commanded velocity times dt exceeded Box2D's b2_maxTranslation (Box2D clips
  /// such a move silently), and the largest such displacement.
  long clipped_steps() const { return clipped_steps_; }
  double max_step_displacement() const { return max_step_displacement_; }

 private:
  void read_positions();
  Model model_;
  std::vector<b2Body*> bodies_;
  State state_;
  ControllerWorkspace workspace_;
  std::vector<FollowerCommand> commands_;
  bool has_pending_ = false;
  long clipped_steps_ = 0;
  double max_step_displacement_ = 0;
};

}  // namespace ptnsb
