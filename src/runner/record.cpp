#include "ptnsb/runner/record.hpp"

#include <optional>
#include <stdexcept>
#include <utility>

#include "ptnsb/io/check_report.hpp"
#include "ptnsb/io/csv_recorder.hpp"
#include "ptnsb/io/summary.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/runner/batch.hpp"
#include "ptnsb/sim/stepper.hpp"

namespace ptnsb {

nlohmann::json run_summary(const Model& model, const RunMetrics& metrics, const RunEnd& end,
                           const CheckReport& report, const RunProvenance& provenance) {
  nlohmann::json summary = make_summary(model, metrics, end, report.findings, provenance);
  summary["check"] = summary_check_json(model, report);  // the numbers behind the findings
  // What drawing adds after the loop; the caller's finish step (workflow/finish_run_folder.hpp)
  // sets it when it draws, so that a run that draws nothing says exactly 0.
  summary["render_seconds"] = 0.0;
  return summary;
}

RecordedRun record_run(const Model& model, const CheckReport& report,
                       const RecordOptions& options) {
  const bool write = !options.out.empty();
  MetricsMonitor metrics;
  std::optional<TrajectoryRecorder> trajectory;
  if (write && options.every > 0)
    trajectory.emplace(options.out / "trajectory.csv", options.every, model.has_turning_robots());
  // What each receiver holds, at the steps trajectory.csv records (the viewer's links).
  std::optional<ReceivedRecorder> received;
  if (trajectory && model.network.present)
    received.emplace(options.out / "received.csv", options.every);
  // The corners ahead of each follower steered along a way (the viewer's planned paths).
  std::optional<WaysRecorder> ways;
  if (trajectory && model.params.wayfinding && model.has_obstacles())
    ways.emplace(options.out / "ways.csv", options.every);
  std::optional<ContactsRecorder> contacts;
  if (write) contacts.emplace(options.out / "contacts.csv");
  std::vector<Monitor*> monitors{&metrics};
  if (contacts) monitors.push_back(&*contacts);
  if (trajectory) monitors.push_back(&*trajectory);
  if (received) monitors.push_back(&*received);
  if (ways) monitors.push_back(&*ways);
  monitors.insert(monitors.end(), options.monitors.begin(), options.monitors.end());

  RunOptions run_options;
  run_options.stop_requested = options.stop_requested;
  run_options.threads = options.threads;
  run_options.controller = options.controller;
  LoopEnd loop;
  loop.end = run_simulation(model, monitors, run_options);
  loop.errors = {trajectory ? trajectory->error() : std::string(),
                 received ? received->error() : std::string(), ways ? ways->error() : std::string(),
                 contacts ? contacts->error() : std::string(),
                 options.monitor_error ? options.monitor_error() : std::string()};
  loop.trajectory_written = trajectory && trajectory->error().empty();
  loop.received = received.has_value();
  loop.ways = ways.has_value();
  loop.metrics = metrics.metrics();
  return finish_recording(model, report, options, std::move(loop));
}

RecordedRun finish_recording(const Model& model, const CheckReport& report,
                             const RecordOptions& options, LoopEnd loop) {
  const bool write = !options.out.empty();
  RecordedRun recorded;
  RunEnd& end = recorded.end;
  end = std::move(loop.end);
  for (const std::string& error : loop.errors) {
    if (!error.empty() && end.status == RunStatus::completed) {
      end.status = RunStatus::failed;
      end.reason = error;
    }
  }
  recorded.trajectory_written = loop.trajectory_written;
  recorded.metrics = std::move(loop.metrics);
  if (write) {
    try {
      write_followers_csv(options.out / "followers.csv", model, recorded.metrics);
      if (model.network.present) {
        write_links_csv(options.out / "links.csv", model, end.links, end.network.steps);
      } else {
        // An earlier run's in a folder run again (--force): it would describe a network this run
        // does not have. remove() takes a link itself, never what it points at.
        std::error_code ignored;
        std::filesystem::remove(options.out / "links.csv", ignored);
      }
      // Likewise, and for a run that records no trajectory: its steps would not match.
      for (const auto& [absent, name] :
           {std::pair{!loop.received, "received.csv"}, std::pair{!loop.ways, "ways.csv"}}) {
        if (!absent) continue;
        std::error_code ignored;
        std::filesystem::remove(options.out / name, ignored);
      }
    } catch (const std::exception& e) {
      if (end.status == RunStatus::completed) {
        end.status = RunStatus::failed;
        end.reason = e.what();
      }
    }
  }
  recorded.summary = run_summary(model, recorded.metrics, end, report, options.provenance);
  if (write) write_summary(options.out / "summary.json", recorded.summary);
  return recorded;
}

RecordedRun record_world(const Batch& batch, int w, const CheckReport& report,
                         const RecordOptions& options) {
  if (options.every != 0 || !options.monitors.empty()) {
    throw std::invalid_argument(
        "record_world: a batch's world records no trajectory and has no monitors of the caller "
        "(expected every = 0 and no monitors)");
  }
  const WorldVerdict verdict = batch.verdict(w);
  if (!verdict.done) {
    throw std::invalid_argument("record_world: world " + std::to_string(w) + " has not ended yet");
  }
  LoopEnd loop;
  loop.end = verdict.end;
  loop.metrics = verdict.metrics;
  // contacts.csv as record_run's ContactsRecorder writes it: at the end, from the final state.
  std::string contacts_error;
  if (!options.out.empty()) {
    ContactsRecorder contacts(options.out / "contacts.csv");
    contacts.on_end(batch.stepper(w).snapshot(), loop.end);
    contacts_error = contacts.error();
  }
  // In record_run's order: trajectory, received, ways (none here), contacts, the caller's.
  loop.errors = {contacts_error, options.monitor_error ? options.monitor_error() : std::string()};
  return finish_recording(batch.model(w), report, options, std::move(loop));
}

}  // namespace ptnsb
