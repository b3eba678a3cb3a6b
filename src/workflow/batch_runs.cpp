#include "workflow/batch_runs.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/base/shell_quote.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/model/compile.hpp"
#include "ptnsb/runner/batch.hpp"
#include "ptnsb/runner/record.hpp"
#include "ptnsb/scene/scene.hpp"
#include "workflow/finish_run_folder.hpp"
#include "workflow/output_estimate.hpp"
#include "workflow/process.hpp"
#include "workflow/run_folder.hpp"

namespace ptnsb::workflow::sweep {
namespace {

using BatchClock = std::chrono::steady_clock;

double seconds_since(BatchClock::time_point start) {
  return std::chrono::duration<double>(BatchClock::now() - start).count();
}

// At most this many worlds at once: enough for every thread to have many, so that the block's
// end waits little on its last world; more would only hold more runs' memory.
constexpr std::size_t kMaxBlockWorlds = 256;
// Each Batch::step call is sized to take about this long, so that a stop is honoured within it.
constexpr double kStepCallSeconds = 0.1;

// The run flags that change how a world is judged (the rest are refused by batch_refusal).
struct BatchJudging {
  bool strict = false;
  bool fail_on_contact = false;
};

BatchJudging batch_judging(const Manifest& m) {
  BatchJudging j;
  for (const std::string& o : m.options) {
    j.strict = j.strict || o == "--strict";
    j.fail_on_contact = j.fail_on_contact || o == "--fail-on-contact";
  }
  return j;
}

// One run of a block, from its compilation to its folder.
struct BatchRun {
  long index = 0;
  const std::vector<std::string>* values = nullptr;
  std::vector<std::string> override_texts;  // `ptnsb run`'s --set arguments, in order
  std::vector<Override> overrides;
  std::shared_ptr<const Model> model;
  CheckReport report;
  std::string log;       // run.log: what `ptnsb run` would have said on stderr
  double seconds = 0;    // the attempt's wall time outside the Batch's steps
  int refused_exit = 0;  // != 0: refused before it stepped (no model), with this exit status
  bool written = false;  // ended: its folder is in place (or it was discarded)
};

// What `ptnsb run` prints of the check's findings (notes too: a sweep's runs are not quiet).
void log_findings(BatchRun& run, const CheckReport& report) {
  for (const Finding& f : report.findings) {
    run.log += "ptnsb: " + std::string(to_string(f.severity)) + ": " + f.message + "\n";
  }
}

// Loads the run's scene with its overrides and judges it, as `ptnsb run` does before it steps;
// a run refused here has refused_exit set and its reason as the last line of its log.
BatchRun prepare_batch_run(const Manifest& m, long index, const std::vector<std::string>& values,
                           const BatchJudging& judging) {
  const auto start = BatchClock::now();
  BatchRun run;
  run.index = index;
  run.values = &values;
  run.override_texts = m.fixed;
  for (std::size_t k = 0; k < m.columns.size(); ++k) {
    run.override_texts.push_back(m.columns[k] + "=" + values[k]);
  }
  try {
    for (const std::string& text : run.override_texts)
      run.overrides.push_back(parse_override(text));
    run.model = std::make_shared<const Model>(load_scene(m.scene, run.overrides));
    run.report = check_gate(*run.model, judging.strict, {},
                            [&](const CheckReport& r) { log_findings(run, r); });
    validate(*run.model);  // what run_simulation checks before it makes a body
  } catch (const RunRefused& e) {
    run.log += e.refusal == Refusal::scene_errors
                   ? std::string("ptnsb: the scene has errors; nothing was run\n")
                   : "ptnsb: " + std::string(e.what()) + "\n";
    run.refused_exit = 2;
  } catch (const SceneError& e) {
    run.log += "ptnsb: " + std::string(e.what()) + "\n";
    run.refused_exit = 2;  // main's status for a scene that does not load
  } catch (const std::exception& e) {
    run.log += "ptnsb: " + std::string(e.what()) + "\n";
    run.refused_exit = 1;
  }
  if (run.refused_exit != 0) run.model.reset();
  run.seconds = seconds_since(start);
  return run;
}

// Writes the run's log and marker into `partial` and moves it into place; then reports it.
void end_batch_attempt(const fs::path& dir, const Manifest& m, BatchRun& run,
                       const fs::path& partial, int exit_code, double seconds,
                       const std::function<void(long, const AttemptEnd&)>& report) {
  AttemptEnd attempt;
  attempt.exit_code = exit_code;
  attempt.seconds = seconds;
  try {
    write_file_atomically(partial / "run.log", run.log);
  } catch (const std::exception& e) {
    if (attempt.exit_code == 0) attempt.exit_code = 1;
    run.log += "ptnsb: " + std::string(e.what()) + "\n";
  }
  attempt.outcome = attempt.exit_code == 0 ? Outcome::completed : Outcome::failed;
  if (attempt.exit_code != 0) attempt.reason = failure_reason(partial, attempt.exit_code);
  attempt.outcome = finish_attempt(dir, run.index, partial, attempt.outcome,
                                   attempt_marker(m, run.index, *run.values, attempt));
  run.written = true;
  report(run.index, attempt);
}

// The folder of world `w` of `batch`, the run `run`, as `ptnsb run` writes it: the folder's rules
// and scene.yaml (prepare_run_folder), contacts.csv, followers.csv, links.csv and summary.json
// (record_world, record_run's writer), the finish step (which draws nothing here), run.log; then
// sweep-run.json and the rename. The summary's command line is the `ptnsb run` line the serial
// engine would have run, which gives the same run.
void write_batch_world(const fs::path& dir, const Manifest& m, const BatchJudging& judging,
                       const Batch& batch, int w, BatchRun& run,
                       const std::function<void(long, const AttemptEnd&)>& report) {
  const auto start = BatchClock::now();
  const fs::path partial = make_partial_dir(dir, run.index);
  std::vector<std::string> argv = run_arguments(m, *run.values, partial);
  argv.insert(argv.begin(), m.ptnsb);
  argv.push_back("--force");
  int exit_code = 0;
  double stepping = 0;
  try {
    RunFolderDef folder;
    folder.out = partial;
    folder.force = true;
    folder.outputs.every = 0;
    folder.scene_source = m.scene;
    folder.overrides = run.overrides;
    folder.origin = "a sweep's batch engine";
    const DirectoryLock lock = prepare_run_folder(*run.model, folder);
    RecordOptions options;
    options.out = partial;
    options.every = 0;
    options.provenance = {run.override_texts, shell_line(argv)};
    RecordedRun recorded = record_world(batch, w, run.report, options);
    FinishDef finish;
    finish.out = partial;
    const FinishResult finished = finish_run_folder(finish, recorded);
    for (const std::string& error : finished.errors) run.log += "ptnsb: " + error + "\n";
    const RunEnd& end = recorded.end;
    stepping = end.wall_seconds;
    char line[160];
    std::snprintf(
        line, sizeof line, "ptnsb: %s after %ld steps in %.2f s (world %d of a batch of %d",
        std::string(to_string(end.status)).c_str(), end.steps, end.wall_seconds, w, batch.worlds());
    run.log += line + std::string(" on ") + std::to_string(batch.threads()) + " thread(s))" +
               (end.reason.empty() ? "" : ": " + end.reason) + "\n";
    if (end.status == RunStatus::completed && judging.fail_on_contact &&
        recorded.metrics.contacts > 0) {
      run.log += "ptnsb: " + fail_on_contact_message(recorded.metrics.contacts) + "\n";
      exit_code = 1;
    } else {
      exit_code = end.status == RunStatus::completed ? 0 : 1;
    }
  } catch (const RunRefused& e) {
    run.log += "ptnsb: " + std::string(e.what()) + "\n";
    exit_code = e.refusal == Refusal::cannot_write_scene ? 1 : 2;
  } catch (const std::exception& e) {
    run.log += "ptnsb: " + std::string(e.what()) + "\n";
    exit_code = 1;
  }
  end_batch_attempt(dir, m, run, partial, exit_code, run.seconds + stepping + seconds_since(start),
                    report);
}

// Steps the worlds of `runs` (one follower count) as one Batch until each has ended, writing each
// as it ends; on a stop, discards the ones still stepping. Returns false when stopped.
bool step_batch(const fs::path& dir, const Manifest& m, const BatchJudging& judging,
                std::vector<BatchRun*>& runs, int threads,
                const std::function<void(long, const AttemptEnd&)>& report) {
  BatchDef def;
  def.threads = threads;
  def.time_worlds = true;  // summary.json's wall_seconds: the world's own steps
  for (const BatchRun* run : runs) def.models.push_back(run->model);
  Batch batch(std::move(def));
  long steps = 16;  // per call, adapted to kStepCallSeconds
  while (true) {
    for (int w = 0; w < batch.worlds(); ++w) {
      BatchRun& run = *runs[static_cast<std::size_t>(w)];
      if (!run.written && batch.done()[static_cast<std::size_t>(w)] != 0) {
        write_batch_world(dir, m, judging, batch, w, run, report);
      }
    }
    if (batch.all_done()) return true;
    if (g_stop_signal.load() != 0) break;
    const auto start = BatchClock::now();
    batch.step(steps);
    const double took = seconds_since(start);
    if (took < kStepCallSeconds / 2) steps = std::min(steps * 2, 1L << 20);
    if (took > kStepCallSeconds * 2) steps = std::max(steps / 2, 1L);
  }
  // Stopped: the worlds still stepping are attempts that did not end by themselves.
  for (int w = 0; w < batch.worlds(); ++w) {
    BatchRun& run = *runs[static_cast<std::size_t>(w)];
    if (run.written) continue;
    AttemptEnd attempt;
    attempt.outcome = Outcome::interrupted;
    attempt.exit_code = 128 + g_stop_signal.load();
    attempt.reason = "interrupted by signal " + std::to_string(g_stop_signal.load());
    attempt.seconds = run.seconds + batch.verdict(w).end.wall_seconds;
    finish_attempt(dir, run.index, make_partial_dir(dir, run.index), Outcome::interrupted, {});
    run.written = true;
    report(run.index, attempt);
  }
  return false;
}

}  // namespace

BatchRefusal batch_refusal(const Manifest& m) {
  const auto has = [&](const std::string& flag) {
    return std::find(m.options.begin(), m.options.end(), flag) != m.options.end();
  };
  const std::string engines = "; run this sweep with --engine serial or --engine parallel";
  if (!has("--no-trajectory")) {
    return {"keep.trajectory",
            "the batch engine keeps no trajectory (its worlds record what summary.json, "
            "contacts.csv and followers.csv need, nothing per step)" +
                engines};
  }
  if (has("--figures")) {
    return {"keep.figures", "the batch engine draws no figures" + engines};
  }
  if (has("--video")) return {"keep.video", "the batch engine draws no video" + engines};
  for (const std::string& o : m.options) {
    if (o.starts_with("--every")) {
      return {"options",
              o + ": the batch engine records no trajectory, which --every decimates" + engines};
    }
    if (o.starts_with("--threads") && o != "--threads=1") {
      return {"options",
              o +
                  ": a batch's world steps on one thread (the engine spreads its worlds over "
                  "--jobs threads instead)" +
                  engines};
    }
  }
  return {};
}

void run_batches(const fs::path& dir, const Manifest& m,
                 const std::vector<std::vector<std::string>>& values,
                 const std::vector<long>& indices, int threads,
                 const std::function<void(long, const AttemptEnd&)>& report) {
  if (const BatchRefusal refusal = batch_refusal(m); !refusal.key.empty()) {
    throw std::invalid_argument((dir / "sweep.json").string() + ": " + refusal.key + ": " +
                                refusal.why);
  }
  const BatchJudging judging = batch_judging(m);
  const double available = available_memory_bytes();
  const double budget = available > 0 ? available / 2 : std::numeric_limits<double>::infinity();
  std::size_t next = 0;
  while (next < indices.size() && g_stop_signal.load() == 0) {
    // A block: the next pending runs, compiled and judged, until they fill the budget.
    std::vector<BatchRun> block;
    block.reserve(kMaxBlockWorlds);
    double bytes = 0;
    while (next < indices.size() && block.size() < kMaxBlockWorlds && bytes < budget) {
      const long index = indices[next++];
      if (is_done(dir, index)) {
        report(index, {Outcome::duplicate, 0, {}, 0});
        continue;
      }
      BatchRun run = prepare_batch_run(m, index, values[static_cast<std::size_t>(index)], judging);
      if (run.refused_exit != 0) {
        end_batch_attempt(dir, m, run, make_partial_dir(dir, index), run.refused_exit, run.seconds,
                          report);
        continue;
      }
      bytes += world_memory_bytes(*run.model, true);
      block.push_back(std::move(run));
    }
    // One Batch per follower count (a Batch's worlds share one), in the order of their first run.
    std::vector<int> counts;
    std::map<int, std::vector<BatchRun*>> by_count;
    for (BatchRun& run : block) {
      const int n = run.model->follower_count();
      if (by_count.find(n) == by_count.end()) counts.push_back(n);
      by_count[n].push_back(&run);
    }
    for (const int n : counts) {
      if (!step_batch(dir, m, judging, by_count[n], threads, report)) return;
    }
  }
}

}  // namespace ptnsb::workflow::sweep
