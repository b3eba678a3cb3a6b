// ptnsb.run: a whole run through the runner (ptnsb/runner/record.hpp), as `ptnsb run` does it,
// with the trajectory kept in NumPy arrays.
#include <pybind11/stl.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <system_error>

#include "bindings.hpp"
#include "ptnsb/base/scene_label.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/io/check_report.hpp"
#include "ptnsb/runner/record.hpp"
#include "ptnsb/scene/scene.hpp"
#include "python_controller.hpp"
#include "workflow/collect.hpp"
#include "workflow/finish_run_folder.hpp"
#include "workflow/render_plan.hpp"
#include "workflow/run_folder.hpp"
#include "workflow/viewer.hpp"

namespace fs = std::filesystem;

namespace ptnsb::python {
namespace {

// The scene's overrides as `--set` texts ("gamma=6"): summary.json's `overrides`, the label.
std::vector<std::string> provenance_overrides(const Scene& scene) {
  std::vector<std::string> texts;
  for (const Override& o : scene.overrides) texts.push_back(workflow::override_text(o));
  return texts;
}

// Agent-samples above which run() refuses to keep the trajectory in memory (about 65 bytes each:
// 6.5 GB); every=K or every=0 shrink it.
constexpr double kMaxArrayRows = 1e8;

// The rows of trajectory.csv, kept in memory: the same samples (every `every`-th step, and the
// last; none for every = 0), the same values, agent 0 the leader; and the Box2D contacts.
class ArrayRecorder : public Monitor {
 public:
  ArrayRecorder(const Model& model, long every) : every_(every) {
    if (every_ <= 0) return;
    const auto samples = static_cast<std::size_t>(model.step_count() / every_ + 2);
    const auto rows = samples * static_cast<std::size_t>(model.follower_count() + 1);
    t_.reserve(samples);
    step_.reserve(samples);
    positions_.reserve(2 * rows);
    inputs_.reserve(2 * rows);
    estimates_.reserve(2 * rows);
    formation_error_.reserve(rows);
    nearest_.reserve(rows);
    conflict_.reserve(rows);
  }

  std::string on_step(const Snapshot& s) override {
    if (every_ <= 0) return {};
    if (s.state.step % every_ == 0 || s.state.step == s.model.step_count()) record(s);
    return {};
  }
  void on_end(const Snapshot& final_snapshot, const RunEnd&) override {
    if (every_ > 0 && last_ != final_snapshot.state.step) record(final_snapshot);
    for (const ContactEvent& c : final_snapshot.contacts) contacts_.push_back(c);
  }

  py::dict arrays(const Model& model) const {
    py::dict d;
    d["contacts"] = contacts(model);
    if (every_ <= 0) return d;
    const auto samples = static_cast<py::ssize_t>(t_.size());
    const py::ssize_t agents = model.follower_count() + 1;
    d["t"] = to_array(t_, {samples});
    py::array_t<std::int64_t> step({samples});
    std::copy(step_.begin(), step_.end(), step.mutable_data());
    d["step"] = step;
    d["positions"] = to_array(positions_, {samples, agents, 2});
    d["inputs"] = to_array(inputs_, {samples, agents, 2});
    d["estimates"] = to_array(estimates_, {samples, agents, 2});
    d["formation_error"] = to_array(formation_error_, {samples, agents});
    d["nearest_distance"] = to_array(nearest_, {samples, agents});
    py::array_t<bool> conflict({samples, agents});
    std::copy(conflict_.begin(), conflict_.end(), conflict.mutable_data());
    d["conflict"] = conflict;
    return d;
  }

 private:
  py::list contacts(const Model& model) const { return contact_dicts(model, contacts_); }

  // As TrajectoryRecorder::write (src/io/csv_recorder.cpp).
  void record(const Snapshot& s) {
    const State& state = s.state;
    t_.push_back(state.time);
    step_.push_back(state.step);
    double leader_nearest = kInfinity;
    for (const Vec2& p : state.position) {
      leader_nearest = std::min(leader_nearest, (p - state.leader_position).norm());
    }
    auto row = [&](const Vec2& p, const Vec2& u, const Vec2& phat, double error, double nearest,
                   bool conflict) {
      positions_.insert(positions_.end(), {p.x(), p.y()});
      inputs_.insert(inputs_.end(), {u.x(), u.y()});
      estimates_.insert(estimates_.end(), {phat.x(), phat.y()});
      formation_error_.push_back(error);
      nearest_.push_back(nearest);
      conflict_.push_back(conflict);
    };
    row(state.leader_position, s.leader_input, state.leader_position, 0.0, leader_nearest, false);
    for (int i = 0; i < s.model.follower_count(); ++i) {
      const FollowerCommand& c = s.commands[i];
      row(state.position[i], c.input, state.estimate[i], formation_error(s.model, state, i),
          c.nearest_distance, c.conflict);
    }
    last_ = state.step;
  }

  long every_;
  long last_ = -1;
  std::vector<double> t_, positions_, inputs_, estimates_, formation_error_, nearest_;
  std::vector<std::int64_t> step_;
  std::vector<bool> conflict_;
  std::vector<ContactEvent> contacts_;
};

// Lets Ctrl-C stop a run: every few hundred steps it takes the GIL and runs Python's signal
// handlers; a KeyboardInterrupt (or any exception they raise) is kept and asks the run to stop
// after its step (status "interrupted", every output written), then run() raises it.
class PythonSignals : public Monitor {
 public:
  explicit PythonSignals(std::atomic<bool>& stop) : stop_(stop) {}
  std::string on_step(const Snapshot& s) override {
    if (s.state.step % 256 != 0 || error_) return {};
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      error_.emplace();  // fetches and clears the exception the handler raised
      stop_.store(true);
    }
    return {};
  }
  // With the GIL held.
  void raise_if_interrupted() {
    if (error_) throw *error_;
  }

 private:
  std::atomic<bool>& stop_;
  std::optional<py::error_already_set> error_;
};

// Stops the run as failed at the step where the user's f raised (after the recorders have seen
// it), naming the exception; ptnsb.run raises it once the folder is finished.
class ControllerFailure : public Monitor {
 public:
  explicit ControllerFailure(const PythonController& law) : law_(law) {}
  std::string on_step(const Snapshot&) override { return law_.failure(); }

 private:
  const PythonController& law_;
};

// A refusal of the pipeline (workflow/run_folder.hpp) as the Python exception a user expects.
[[noreturn]] void raise(const workflow::RunRefused& e) {
  switch (e.refusal) {
    case workflow::Refusal::scene_errors:
    case workflow::Refusal::strict:
      throw CheckRefused{e.what(), findings_json(e.findings)};
    case workflow::Refusal::out_not_directory:
      PyErr_SetString(PyExc_NotADirectoryError, e.what());
      break;
    case workflow::Refusal::out_not_empty:
    case workflow::Refusal::busy:
      PyErr_SetString(PyExc_FileExistsError, e.what());
      break;
    case workflow::Refusal::no_memory:
      PyErr_SetString(PyExc_MemoryError, e.what());
      break;
    case workflow::Refusal::no_space:
    case workflow::Refusal::cannot_create:
    case workflow::Refusal::cannot_write_scene:
      PyErr_SetString(PyExc_OSError, e.what());
      break;
  }
  throw py::error_already_set();
}

// "off", "on", "auto" (ptnsb.run's False, True, "auto") as the program's --no-X, --X, default.
workflow::Output output_of(const std::string& value, const char* what) {
  if (value == "off") return workflow::Output::off;
  if (value == "on") return workflow::Output::on;
  if (value == "auto") return workflow::Output::automatic;
  throw std::invalid_argument(std::string(what) + ": expected False, True or 'auto', got '" +
                              value + "'");
}

// What the run draws: the program's plan_render (workflow/render_plan.hpp) for `video` and
// `figures` as asked. The render module is looked for beside the Python module: where it is not
// found, "auto" makes no video (with a warning, as the program's note), True is refused.
workflow::RenderPlan python_render_plan(workflow::RenderRequest& request, const Model& model,
                                        bool have_trajectory) {
  try {
    return workflow::plan_render(request, model, have_trajectory);
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    if (request.video != workflow::Output::automatic || why.rfind("render:", 0) != 0) throw;
    request.video = workflow::Output::off;
    workflow::RenderPlan plan = workflow::plan_render(request, model, have_trajectory);
    plan.notes.push_back("no video: " + why);
    return plan;
  }
}

py::dict run(const Scene& scene, const std::optional<std::string>& out, int threads, long every,
             bool force, bool strict, py::object controller, const std::string& video,
             const std::string& figures) {
  const Model& model = *scene.model;
  check_threads(threads);
  if (!controller.is_none() && !PyCallable_Check(controller.ptr())) {
    throw py::type_error(
        "run: expected controller to be a function f(view) -> (N, 2) array, or None for the "
        "scene's own law, got " +
        py::str(py::type::of(controller)).cast<std::string>());
  }
  if (every < 0) throw std::invalid_argument("every: expected 0 (no trajectory) or K >= 1");
  const double samples = every > 0 ? static_cast<double>(model.step_count() / every + 2) : 0;
  if (samples * (model.follower_count() + 1) > kMaxArrayRows) {
    throw std::invalid_argument(
        "every: " + std::to_string(model.follower_count() + 1) + " agents x " +
        std::to_string(model.step_count() + 1) + " samples would keep more than 1e8 rows of the " +
        "trajectory in memory; record fewer with every=K, or none with every=0");
  }

  workflow::RenderRequest request;
  request.video = output_of(video, "video");
  request.figures = output_of(figures, "figures");
  request.title = scene_label(model.name, provenance_overrides(scene));
  request.finish_later = true;  // the video is finished while the figures are made
  if (!out && (request.video == workflow::Output::on || request.figures == workflow::Output::on)) {
    throw std::invalid_argument("video=True and figures=True need a run folder: give out=DIR");
  }
  if (!out) request.video = request.figures = workflow::Output::off;
  const workflow::RenderPlan plan = python_render_plan(request, model, every > 0);

  // The pipeline of `ptnsb run` (workflow/run_folder.hpp), in its order, in Python's words.
  const workflow::OptionWords words = workflow::python_words();
  CheckReport report;
  std::optional<workflow::DirectoryLock> folder_lock;  // held until the run's files are closed
  RunProvenance provenance;
  provenance.overrides = provenance_overrides(scene);
  provenance.command_line = "python: ptnsb.run";
  if (!controller.is_none()) {
    // Which law ran: scene.yaml's parameters.controller reruns the scene's own, not f.
    const py::object name = py::getattr(controller, "__qualname__", py::str(py::repr(controller)));
    provenance.command_line += "(controller=" + py::str(name).cast<std::string>() + ")";
  }
  try {
    report = workflow::check_gate(model, strict, words);
    if (out) {
      workflow::RunFolderDef folder;
      folder.out = *out;
      folder.force = force;
      folder.outputs.every = every;
      folder.outputs.figures = plan.figures;
      folder.outputs.video = plan.video;
      folder.outputs.frames = plan.frame_count;
      folder.outputs.width = request.width;
      folder.outputs.height = request.height;
      if (plan.figures) folder.outputs.shrink.emplace_back("figures=False");
      if (plan.video) folder.outputs.shrink.emplace_back("video=False");
      // scene.yaml when the scene came from a file or a built-in name (which it re-reads).
      folder.scene_source = scene.source;
      folder.overrides = scene.overrides;
      folder.origin = "Python: ptnsb.run";
      folder.words = words;
      folder_lock.emplace(workflow::prepare_run_folder(model, folder));
    }
  } catch (const workflow::RunRefused& e) {
    raise(e);
  }

  // Why "auto" draws no video or figures (the program's notes); the viewer is planned below.
  for (const std::string& note : plan.notes) {
    if (note.rfind("no viewer", 0) == 0) continue;
    const std::string text = "ptnsb.run: " + note;
    if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) < 0) throw py::error_already_set();
  }
  // The video's frames, drawn beside the loop on the render module's threads (as the program's).
  std::unique_ptr<Monitor> frames;
  if (out) frames = workflow::make_frame_recorder(request, model, *out, plan);

  std::atomic<bool> stop{false};
  ArrayRecorder arrays(model, every);
  PythonSignals signals(stop);
  std::shared_ptr<PythonController> law;
  std::optional<ControllerFailure> law_failure;
  if (!controller.is_none()) {
    law = std::make_shared<PythonController>(controller, scene.model,
                                             PythonController::OnError::stop, &stop);
    law_failure.emplace(*law);
  }
  RecordOptions options;
  options.controller = law;
  if (out) options.out = *out;
  options.every = every;
  options.threads = threads;
  options.stop_requested = &stop;
  options.monitors.push_back(&arrays);
  options.monitors.push_back(&signals);
  if (law_failure) options.monitors.push_back(&*law_failure);
  if (frames) options.monitors.push_back(frames.get());
  options.monitor_error = [&] { return workflow::frame_recorder_error(frames.get()); };
  options.provenance = provenance;
  RecordedRun recorded;
  {
    py::gil_scoped_release release;
    recorded = record_run(model, report, options);
  }
  // viewer.html and summary.json's render_seconds, as `ptnsb run` finishes its folder
  // (workflow/finish_run_folder.hpp): a failed viewer fails the run in the summary, as there, and
  // is said as a warning, since the run and its other files are complete.
  if (out) {
    workflow::FinishDef finish;
    finish.out = *out;
    // As `ptnsb run` plans it: a page for every scene it can hold (workflow/viewer.hpp).
    finish.viewer = model.follower_count() <= workflow::kMaxViewerFollowers;
    finish.figures = plan.figures;
    finish.frames = frames.get();
    finish.viewer_label = request.title;
    workflow::FinishResult finished;
    {
      py::gil_scoped_release release;  // the video's last frames and gnuplot: no Python
      finished = workflow::finish_run_folder(finish, recorded);
    }
    for (const std::string& error : finished.errors) {
      if (PyErr_WarnEx(PyExc_RuntimeWarning, error.c_str(), 1) < 0) throw py::error_already_set();
    }
  }
  if (law) {
    if (std::exception_ptr error = law->take_error()) rethrow_controller_error(error);
  }
  signals.raise_if_interrupted();

  py::dict result = arrays.arrays(model);
  result["summary"] = to_python(recorded.summary);
  return result;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("_run", &run, py::arg("scene"), py::arg("out"), py::arg("threads"), py::arg("every"),
        py::arg("force"), py::arg("strict"), py::arg("controller") = py::none(),
        py::arg("video") = "off", py::arg("figures") = "off");
  // results.csv's column order of summary metrics, for ptnsb.monte_carlo's DataFrame.
  m.def("_order_result_metrics", [](std::vector<std::string> metrics) {
    workflow::order_result_metrics(metrics);
    return metrics;
  });
}

}  // namespace ptnsb::python
