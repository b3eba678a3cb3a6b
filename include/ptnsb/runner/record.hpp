#pragma once
/// A recorded run: the closed loop on Box2D with the recorders of `ptnsb run` (the metrics,
/// trajectory.csv, contacts.csv, followers.csv) and its summary.json, in one place for the program
/// and the Python module, so that both write the same run folder byte for byte (docs/outputs.md).
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/checks/run_metrics.hpp"
#include "ptnsb/controller/nominal_controller.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb {

class Batch;

struct RecordOptions {
  /// The run folder, which must exist: trajectory.csv, contacts.csv, followers.csv and summary.json
  /// are written in it. Empty: no file is written (the summary is still made and returned).
  std::filesystem::path out;
  /// trajectory.csv records every `every`-th step (and always the last); 0: no trajectory.csv.
  long every = 1;
  /// Threads of the controller's loop (RunOptions::threads): results are bit-identical for any.
  int threads = 1;
  /// Set to stop after the current step with RunStatus::interrupted (RunOptions).
  const std::atomic<bool>* stop_requested = nullptr;
  /// The caller's own monitors (progress, video frames, in-memory arrays), run after the recorders
  /// on every step.
  std::vector<Monitor*> monitors;
  /// Called once after the run, before the summary is made: a non-empty error of the caller's
  /// monitors fails a run that had completed, as a recorder's error does.
  std::function<std::string()> monitor_error;
  /// How the run was asked for (summary.json's `overrides` and `command_line`).
  RunProvenance provenance;
  /// The nominal law (RunOptions::controller); null: the one the scene's parameters.controller
  /// names. Python's ptnsb.run(controller=f) gives its own.
  std::shared_ptr<NominalController> controller;
};

struct RecordedRun {
  RunEnd end;              ///< status failed if a recorder or monitor_error reported an error
  RunMetrics metrics;      ///< what MetricsMonitor measured
  nlohmann::json summary;  ///< as written to summary.json
  bool trajectory_written = false;  ///< trajectory.csv was recorded without an error
};

/// summary.json of a run that has done `end` with `metrics` (MetricsMonitor's, after its on_end):
/// make_summary with "check" (summary_check_json of `report`) and "render_seconds" 0, which the
/// run's finish step sets when it draws. What record_run writes, and what Python's
/// Simulation.summary() returns for the run so far.
nlohmann::json run_summary(const Model& model, const RunMetrics& metrics, const RunEnd& end,
                           const CheckReport& report, const RunProvenance& provenance);

/// What a run's recorders hold when its loop has ended, for finish_recording().
struct LoopEnd {
  RunEnd end;          ///< how the loop ended (run_simulation's, or a Batch world's verdict)
  RunMetrics metrics;  ///< what MetricsMonitor measured, after its on_end
  /// The recorders' and the caller's errors, in order ("" for none): the first fails a run that
  /// had completed.
  std::vector<std::string> errors;
  bool trajectory_written = false;  ///< trajectory.csv was recorded without an error
  /// received.csv and ways.csv were recorded; when not, an earlier run's in the folder is removed.
  bool received = false, ways = false;
};

/// The end of record_run, after the loop: folds `loop.errors` into its status, writes
/// followers.csv and links.csv (removing an earlier run's links.csv, received.csv and ways.csv
/// this run did not record) when options.out is set, makes the summary (run_summary) and writes
/// summary.json. One function for record_run and record_world, so that a run and a Batch's world
/// of the same Model write the same files. Throws std::runtime_error if summary.json cannot be
/// written.
RecordedRun finish_recording(const Model& model, const CheckReport& report,
                             const RecordOptions& options, LoopEnd loop);

/// The run folder of world `w` of `batch` (ptnsb/runner/batch.hpp), which has ended: what
/// record_run writes for the same Model with options.every = 0 (no trajectory): contacts.csv (a
/// ContactsRecorder at the world's final state), followers.csv, links.csv and summary.json, the
/// same bytes but for summary.json's process measurements (wall_seconds is the world's own
/// stepping time; peak_rss_bytes the process's). The sweep's batch engine writes each run with it.
/// Throws std::invalid_argument for options.every != 0, caller's monitors or a world not done;
/// otherwise as finish_recording.
RecordedRun record_world(const Batch& batch, int w, const CheckReport& report,
                         const RecordOptions& options);

/// Runs `model` on Box2D (run_simulation of ptnsb/plant/box2d_simulation.hpp) with the recorders
/// of `ptnsb run`, then makes the summary (make_summary, with "check": summary_check_json of
/// `report`) and, when options.out is set, writes it to out/summary.json atomically. `report` is
/// check_scene(model), already judged by the caller (a scene with errors is not run). Throws
/// std::runtime_error if a file cannot be created or summary.json cannot be written, ModelError if
/// `model` is not valid.
RecordedRun record_run(const Model& model, const CheckReport& report, const RecordOptions& options);

}  // namespace ptnsb
