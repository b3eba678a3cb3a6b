#pragma once
/// Many worlds of one scene in one process, for Monte Carlo runs and learning: W worlds, each its
/// own plant and Stepper (one thread each) over an immutable Model, stepped together over a
/// thread pool, their states gathered into contiguous arrays after every step() (docs/python.md,
/// "Many worlds").
///
/// A world is stepped by one task at a time, from start to end of a step() call, and worlds share
/// nothing mutable (a shared Model is immutable; every random number is a pure function of the
/// world's seeds and the step, base/counter_random.hpp), so each world's trajectory is the one the
/// same Model gives alone (a Stepper on the same plant, ptnsb run, ptnsb.Simulation), bit for
/// bit, for any thread count and any other worlds.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

class ThreadPool;
class Stepper;

/// The plant each world moves on.
enum class BatchPlant {
  box2d,       ///< a Box2DPlant per world, as `ptnsb run` and ptnsb.Simulation run a scene
  integrator,  ///< an IntegratorPlant per world: exact integration, no contacts (no Box2D)
};

/// What a Batch is made of.
struct BatchDef {
  /// Each world's Model, one per world (compile_worlds(), ptnsb/scene/worlds.hpp, makes them from
  /// a scene with per-world overrides and seeds); worlds may share one. Every Model has the same
  /// follower count.
  std::vector<std::shared_ptr<const Model>> models;
  /// Threads the worlds are spread over (0: the hardware concurrency; at most one per world).
  /// Results are bit-identical for any value.
  int threads = 1;
  BatchPlant plant = BatchPlant::box2d;
  /// Measure each world's own stepping time (verdict().end.wall_seconds, else 0): two clock reads
  /// per world and step() call, which a step(1) of small worlds would feel.
  bool time_worlds = false;
};

/// How a world's run stands, and what it achieved so far.
struct WorldVerdict {
  bool done = false;  ///< the run has ended (its last step, or a monitor stopped it)
  /// How it ended (status completed while not done), its steps, threads and network counters, as
  /// run_simulation's RunEnd; wall_seconds is the wall time its steps took so far (on whichever
  /// thread stepped it) with BatchDef::time_worlds, else 0.
  RunEnd end;
  /// summary.json's metrics (checks/run_metrics.hpp), as if the run ended at the current step:
  /// contacts, time_to_formation, max_formation_error_final, ...
  RunMetrics metrics;
};

class Batch {
 public:
  /// Every world at t0. Throws std::invalid_argument for no models, a null one, threads < 0, or
  /// worlds of different follower counts (naming the world), ModelError (model/model.hpp) for a
  /// Model that is not valid.
  explicit Batch(BatchDef def);
  ~Batch();
  Batch(const Batch&) = delete;  // its steppers refer to its plants and models
  Batch& operator=(const Batch&) = delete;

  /// Every world at t0 again (a new plant, stepper and metrics each); `models`, when given (one
  /// per world, of the same follower count), replace the worlds' Models (new seeds or overrides).
  void reset(std::optional<std::vector<std::shared_ptr<const Model>>> models = std::nullopt);

  /// Up to n steps of every world that is not done (a done world costs nothing), as
  /// ptnsb.Simulation.step(n) takes them: a world is done as soon as its last step
  /// (Model::step_count()) is taken or a monitor stops it, and then not stepped again. Returns the
  /// world-steps taken. `commands`, when not empty, has worlds() * followers() velocities (world
  /// major, then follower, m/s): the nominal commands of these n steps in every world instead of
  /// its law, filtered as the law's would be (Simulation.step(commands=)); every one must be
  /// finite (std::invalid_argument naming the world and follower, before any world moves).
  long step(long n = 1, std::span<const Vec2> commands = {});

  int worlds() const { return static_cast<int>(worlds_.size()); }
  int followers() const { return followers_; }
  /// Threads the worlds are stepped on.
  int threads() const;

  // The arrays of every world's current state, world major then follower: (W, N, 2) for the
  // vectors, (W, N) for the formation errors, (W, 2) for the leaders, (W) for done. They are
  // written in place by step() and reset() (never reallocated for the batch's life).

  /// p_i of every follower (read back from the plant), W x N x 2.
  std::span<const double> positions() const { return positions_; }
  /// The velocities the plant held over the last step (u_i + w_i), W x N x 2; zero at t0.
  std::span<const double> velocities() const { return velocities_; }
  /// The observer estimates phat_i of the leader's position, W x N x 2.
  std::span<const double> estimates() const { return estimates_; }
  /// |p_i - p_L - delta_i| of every follower (state.hpp's formation_error()), W x N.
  std::span<const double> formation_errors() const { return formation_errors_; }
  /// p_L of every world, W x 2.
  std::span<const double> leader_positions() const { return leader_positions_; }
  /// 1 for a world that is done, else 0, W.
  std::span<const std::uint8_t> done() const { return done_; }
  /// True when every world is done.
  bool all_done() const;

  /// World w's verdict so far (0 <= w < worlds(); std::out_of_range otherwise).
  WorldVerdict verdict(int w) const;
  /// World w's stepper (its state, commands, network counters) and its Model.
  const Stepper& stepper(int w) const;
  const Model& model(int w) const;

 private:
  struct World;
  void start(World& world, std::shared_ptr<const Model> model);
  void share_step_values();
  void gather(int w);
  const World& world_at(int w) const;

  BatchPlant plant_ = BatchPlant::box2d;
  bool time_worlds_ = false;
  int followers_ = 0;
  std::vector<std::unique_ptr<World>> worlds_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<double> positions_, velocities_, estimates_, formation_errors_, leader_positions_;
  std::vector<std::uint8_t> done_;
};

}  // namespace ptnsb
