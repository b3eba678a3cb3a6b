#include "ptnsb/runner/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>
#include <utility>

#include "base/shared_step_values.hpp"
#include "base/thread_pool.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/plant/box2d_plant.hpp"
#include "ptnsb/sim/integrator_plant.hpp"
#include "ptnsb/sim/simulation.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {

// One world: a Model, its plant, a Stepper (one thread) and the metrics monitor, as
// ptnsb.Simulation holds them. Never moved once made (the stepper refers to the plant).
struct Batch::World {
  std::shared_ptr<const Model> model;
  std::unique_ptr<Plant> plant;
  std::shared_ptr<ExternalCommands> external;  // the commands of step(commands=)
  std::unique_ptr<Stepper> stepper;
  std::unique_ptr<MetricsMonitor> metrics;  // stops at the first non-finite value, as a run does
  bool done = false;
  RunStatus status = RunStatus::completed;
  std::string reason;
  double seconds = 0;  // wall time of this world's steps, as run_simulation's wall_seconds

  // One Stepper::step; returns whether the state moved (Simulation's advance()).
  bool advance() {
    Monitor* monitors[] = {metrics.get()};
    const long before = stepper->state().step;
    const Stepper::Outcome outcome = stepper->step(monitors);
    if (outcome.stop) {
      done = true;
      status = outcome.status;
      reason = outcome.reason;
    }
    return stepper->state().step != before;
  }

  // Up to n steps, as Simulation.step(n) takes them; returns how many moved the state.
  long run(long n) {
    long taken = 0;
    while (taken < n && !done) {
      if (!advance()) break;  // a monitor stopped the run: the state did not move
      ++taken;
      // The last step: the monitors see the final sample at once, so done is true now.
      if (!done && stepper->state().step == model->step_count()) advance();
    }
    return taken;
  }
};

namespace {

void check_models(const std::vector<std::shared_ptr<const Model>>& models, std::size_t worlds) {
  if (models.empty()) throw std::invalid_argument("Batch: expected at least one world, got none");
  if (worlds != 0 && models.size() != worlds) {
    throw std::invalid_argument("Batch: expected one model per world (" + std::to_string(worlds) +
                                "), got " + std::to_string(models.size()));
  }
  for (std::size_t w = 0; w < models.size(); ++w) {
    if (!models[w]) throw std::invalid_argument("Batch: world " + std::to_string(w) + ": no model");
    if (models[w]->follower_count() != models.front()->follower_count()) {
      throw std::invalid_argument(
          "Batch: world " + std::to_string(w) + " has " +
          std::to_string(models[w]->follower_count()) + " followers and world 0 " +
          std::to_string(models.front()->follower_count()) + "; a batch's worlds have one count");
    }
  }
}

void copy_vectors(std::span<const Vec2> from, double* to) {
  for (const Vec2& v : from) {
    *to++ = v.x();
    *to++ = v.y();
  }
}

}  // namespace

Batch::Batch(BatchDef def) : plant_(def.plant), time_worlds_(def.time_worlds) {
  check_models(def.models, 0);
  if (def.threads < 0) {
    throw std::invalid_argument("Batch: expected threads >= 0 (0: all hardware threads), got " +
                                std::to_string(def.threads));
  }
  const std::size_t count = def.models.size();
  followers_ = def.models.front()->follower_count();
  const std::size_t vectors = count * static_cast<std::size_t>(followers_) * 2;
  positions_.assign(vectors, 0.0);
  velocities_.assign(vectors, 0.0);
  estimates_.assign(vectors, 0.0);
  formation_errors_.assign(vectors / 2, 0.0);
  leader_positions_.assign(count * 2, 0.0);
  done_.assign(count, 0);
  // No thread that would have no world to step.
  const std::size_t threads =
      std::min(static_cast<std::size_t>(ThreadPool::resolve(def.threads)), count);
  pool_ = std::make_unique<ThreadPool>(static_cast<int>(threads));
  worlds_.reserve(count);
  for (std::size_t w = 0; w < count; ++w) {
    worlds_.push_back(std::make_unique<World>());
    start(*worlds_.back(), std::move(def.models[w]));
    gather(static_cast<int>(w));
  }
  share_step_values();
}

Batch::~Batch() = default;

// The worlds that share a Model share its per-step values (Stepper::share_step_values): what the
// first of them computes at a step, the others read, the bits they would have computed. A Model
// of one world has none, nor one of more than SharedStepValues::kMaxSteps steps (its tables would
// grow with the run: a billion steps would be 66 GB).
void Batch::share_step_values() {
  std::map<const Model*, int> worlds_of;
  for (const auto& world : worlds_) ++worlds_of[world->model.get()];
  std::map<const Model*,
           std::pair<std::shared_ptr<SharedStepValues>, std::shared_ptr<SharedStepValues>>>
      tables;
  for (const auto& world : worlds_) {
    const Model* model = world->model.get();
    if (worlds_of[model] < 2 || model->step_count() > SharedStepValues::kMaxSteps) continue;
    auto& [inputs, gains] = tables[model];
    if (!inputs) {
      inputs = std::make_shared<SharedStepValues>(model->step_count());
      gains = std::make_shared<SharedStepValues>(model->step_count());
    }
    world->stepper->share_step_values(inputs, gains);
  }
}

int Batch::threads() const {
  return pool_->threads();
}

void Batch::start(World& world, std::shared_ptr<const Model> model) {
  validate(*model);  // before any body is made of it, as run_simulation does
  world.stepper.reset();
  world.model = std::move(model);
  if (plant_ == BatchPlant::box2d) {
    world.plant = std::make_unique<Box2DPlant>(*world.model);
  } else {
    world.plant = std::make_unique<IntegratorPlant>(*world.model);
  }
  world.external = std::make_shared<ExternalCommands>(world.model->follower_count());
  world.stepper = std::make_unique<Stepper>(*world.model, *world.plant, 1);
  world.metrics = std::make_unique<MetricsMonitor>();
  world.done = false;
  world.status = RunStatus::completed;
  world.reason.clear();
  world.seconds = 0;
}

void Batch::reset(std::optional<std::vector<std::shared_ptr<const Model>>> models) {
  if (models) check_models(*models, worlds_.size());
  if (models && models->front()->follower_count() != followers_) {
    throw std::invalid_argument("Batch.reset: the models have " +
                                std::to_string(models->front()->follower_count()) +
                                " followers and the batch " + std::to_string(followers_));
  }
  for (std::size_t w = 0; w < worlds_.size(); ++w) {
    World& world = *worlds_[w];
    start(world, models ? std::move((*models)[w]) : world.model);
    gather(static_cast<int>(w));
  }
  share_step_values();
}

void Batch::gather(int w) {
  const World& world = *worlds_[static_cast<std::size_t>(w)];
  const State& state = world.stepper->state();
  const std::size_t at = static_cast<std::size_t>(w) * static_cast<std::size_t>(followers_);
  copy_vectors(state.position, positions_.data() + 2 * at);
  copy_vectors(world.stepper->velocities(), velocities_.data() + 2 * at);
  copy_vectors(state.estimate, estimates_.data() + 2 * at);
  for (int i = 0; i < followers_; ++i) {
    formation_errors_[at + static_cast<std::size_t>(i)] = formation_error(*world.model, state, i);
  }
  leader_positions_[2 * static_cast<std::size_t>(w)] = state.leader_position.x();
  leader_positions_[2 * static_cast<std::size_t>(w) + 1] = state.leader_position.y();
  done_[static_cast<std::size_t>(w)] = world.done ? 1 : 0;
}

long Batch::step(long n, std::span<const Vec2> commands) {
  if (n < 0) throw std::invalid_argument("Batch.step: expected n >= 0, got " + std::to_string(n));
  const std::size_t per_world = static_cast<std::size_t>(followers_);
  if (!commands.empty()) {
    if (commands.size() != worlds_.size() * per_world) {
      throw std::invalid_argument("Batch.step: expected " + std::to_string(worlds_.size()) + " x " +
                                  std::to_string(followers_) + " commands, got " +
                                  std::to_string(commands.size()));
    }
    for (std::size_t k = 0; k < commands.size(); ++k) {
      if (!std::isfinite(commands[k].x()) || !std::isfinite(commands[k].y())) {
        throw std::invalid_argument("Batch.step: the command of world " +
                                    std::to_string(k / per_world) + ", follower " +
                                    std::to_string(k % per_world) + " is not finite");
      }
    }
    for (std::size_t w = 0; w < worlds_.size(); ++w) {
      worlds_[w]->external->set(commands.subspan(w * per_world, per_world));
    }
  }
  // The worlds still running, handed out a run of neighbours at a time to whichever thread is
  // free: a world is stepped by one task, so the thread count and the order change no bit. Runs of
  // neighbours, so that two threads seldom write the same cache lines of the gathered arrays (a
  // world's positions are 64 bytes, its done flag one) and take the counter less often; a few per
  // thread, so that the threads end together.
  std::vector<int> live;
  for (std::size_t w = 0; w < worlds_.size(); ++w) {
    if (!worlds_[w]->done) live.push_back(static_cast<int>(w));
  }
  if (n == 0 || live.empty()) return 0;
  std::atomic<std::size_t> next{0};
  std::atomic<long> taken{0};
  std::vector<std::exception_ptr> errors(live.size());
  const std::size_t run = std::clamp<std::size_t>(
      live.size() / (8 * static_cast<std::size_t>(pool_->threads())), 1, 16);
  const auto run_worlds = [&](std::int64_t, std::int64_t) {
    long mine = 0;
    for (std::size_t first = next.fetch_add(run); first < live.size();
         first = next.fetch_add(run)) {
      for (std::size_t k = first; k < std::min(first + run, live.size()); ++k) {
        const int w = live[k];
        World& world = *worlds_[static_cast<std::size_t>(w)];
        // Two clock reads per world and call: 11 % more time per env step with Box2D, 18 % with
        // the integrator, on step(1) of 1024 paper worlds (ptnsb_batch_bench --one-step-calls
        // --sizes 1024 --threads 1, with and without): only when asked (BatchDef::time_worlds).
        const auto started = time_worlds_ ? std::chrono::steady_clock::now()
                                          : std::chrono::steady_clock::time_point{};
        try {
          if (commands.empty()) {
            mine += world.run(n);
          } else {
            // The commands replace the world's law for these steps; the law keeps its state.
            const std::shared_ptr<NominalController> law = world.stepper->controller();
            world.stepper->set_controller(world.external);
            struct Restore {
              Stepper& stepper;
              const std::shared_ptr<NominalController>& law;
              ~Restore() { stepper.set_controller(law); }
            } restore{*world.stepper, law};
            mine += world.run(n);
          }
        } catch (...) {
          errors[k] = std::current_exception();
        }
        if (time_worlds_) {
          world.seconds +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        }
        gather(w);
      }
    }
    taken += mine;
  };
  pool_->parallel_for(pool_->threads(), run_worlds, 1);
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return taken;
}

bool Batch::all_done() const {
  for (const std::uint8_t d : done_) {
    if (d == 0) return false;
  }
  return true;
}

const Batch::World& Batch::world_at(int w) const {
  if (w < 0 || w >= worlds()) {
    throw std::out_of_range("Batch: expected a world in [0, " + std::to_string(worlds()) +
                            "), got " + std::to_string(w));
  }
  return *worlds_[static_cast<std::size_t>(w)];
}

WorldVerdict Batch::verdict(int w) const {
  const World& world = world_at(w);
  // The monitor's copy is ended at the current state, as Simulation.summary() ends it.
  MetricsMonitor metrics = *world.metrics;
  RunEnd end =
      run_end_of(*world.stepper, world.done ? world.status : RunStatus::completed, world.reason);
  end.wall_seconds = world.seconds;
  metrics.on_end(world.stepper->snapshot(), end);
  WorldVerdict verdict;
  verdict.done = world.done;
  verdict.end = end;
  verdict.metrics = metrics.metrics();
  return verdict;
}

const Stepper& Batch::stepper(int w) const {
  return *world_at(w).stepper;
}

const Model& Batch::model(int w) const {
  return *world_at(w).model;
}

}  // namespace ptnsb
