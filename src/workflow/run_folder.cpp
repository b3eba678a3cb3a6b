#include "workflow/run_folder.hpp"

#include <cstdio>
#include <optional>
#include <system_error>

#include "ptnsb/base/file_name.hpp"
#include "ptnsb/base/version.hpp"
#include "workflow/output_estimate.hpp"

namespace fs = std::filesystem;

namespace ptnsb::workflow {
namespace {

std::string first(const std::vector<Finding>& findings, Severity severity) {
  for (const Finding& f : findings) {
    if (f.severity == severity) return f.message;
  }
  return {};
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// Refuses (no_space, no_memory; with the estimate and the options that shrink it) a run whose
// outputs exceed the free space of `out`'s file system or whose memory exceeds MemAvailable.
void check_fits(const Model& model, const OutputPlan& plan, const fs::path& out,
                const OptionWords& words) {
  RunSize size = run_size_of(model);
  size.every = plan.every;
  size.figures = plan.figures;
  size.frames = plan.frames;
  size.video = plan.video;
  size.png = plan.png;
  size.width = plan.width;
  size.height = plan.height;
  size.viewer = plan.viewer;
  const OutputEstimate e = estimate_outputs(size);
  // The options that shrink what was estimated, for both messages.
  std::vector<std::string> shrink;
  if (plan.every > 0) {
    char rows[96];
    std::snprintf(rows, sizeof rows, " (now %ld: %.0f rows)", plan.every, e.trajectory_rows);
    shrink.insert(shrink.end(), {words.every + rows, words.no_trajectory});
  }
  shrink.insert(shrink.end(), plan.shrink.begin(), plan.shrink.end());

  char text[512];
  const double free = free_disk_bytes(out);
  if (free >= 0 && e.disk_bytes() > free) {
    std::vector<std::string> parts;
    for (auto [name, bytes] : {std::pair{"trajectory.csv", e.trajectory_bytes},
                               {"figures/", e.figures_bytes},
                               {"video.mp4", e.video_bytes},
                               {"frames/", e.frames_bytes},
                               {"viewer.html", e.viewer_bytes},
                               {"received.csv", e.received_bytes},
                               {"ways.csv", e.ways_bytes},
                               {"followers.csv", e.followers_bytes},
                               {"summary.json and contacts.csv", e.fixed_bytes}}) {
      if (bytes > 0) parts.push_back(std::string(name) + " " + describe_bytes(bytes));
    }
    const std::string advice =
        shrink.empty() ? "free some space" : "shrink them with " + joined(shrink);
    std::snprintf(text, sizeof text, "the outputs would take about %s (%.0f bytes: ",
                  describe_bytes(e.disk_bytes()).c_str(), e.disk_bytes());
    std::string message = words.prefix + text + joined(parts);
    std::snprintf(text, sizeof text, "), more than the %s (%.0f bytes) free on the file system of ",
                  describe_bytes(free).c_str(), free);
    message += text + out.string() + "; " + advice + "; nothing was run";
    throw RunRefused(Refusal::no_space, message);
  }
  const double memory = available_memory_bytes();
  if (memory >= 0 && e.memory_bytes > memory) {
    shrink.insert(shrink.begin(), "fewer followers");
    std::snprintf(text, sizeof text,
                  "the run would need about %s (%.0f bytes) of memory (%d followers at about 2 kB "
                  "each, plus the outputs' buffers), more than the %s (%.0f bytes) available "
                  "(MemAvailable in /proc/meminfo); shrink it with ",
                  describe_bytes(e.memory_bytes).c_str(), e.memory_bytes, model.follower_count(),
                  describe_bytes(memory).c_str(), memory);
    throw RunRefused(Refusal::no_memory,
                     words.prefix + text + joined(shrink) + "; nothing was run");
  }
}

}  // namespace

OptionWords python_words() {
  OptionWords words;
  words.prefix = "out: ";
  words.out = "out";
  words.force = "pass force=True";
  words.strict = "strict";
  words.every = "every=K";
  words.no_trajectory = "every=0";
  return words;
}

std::string fail_on_contact_message(long contacts) {
  return "--fail-on-contact: Box2D reported " + std::to_string(contacts) + " contact(s)";
}

std::string override_text(const Override& o) {
  return o.key + "=" + o.value;
}

CheckReport check_gate(const Model& model, bool strict, const OptionWords& words,
                       const std::function<void(const CheckReport&)>& show) {
  CheckReport report = check_scene(model);
  if (show) show(report);
  if (const std::string error = first(report.findings, Severity::error); !error.empty()) {
    throw RunRefused(Refusal::scene_errors, "the scene has errors; nothing was run: " + error,
                     report.findings);
  }
  if (const std::string warning = first(report.findings, Severity::warning);
      strict && !warning.empty()) {
    throw RunRefused(Refusal::strict,
                     words.strict +
                         ": the scene violates the paper's assumptions; nothing was "
                         "run: " +
                         warning,
                     report.findings);
  }
  return report;
}

DirectoryLock prepare_run_folder(const Model& model, const RunFolderDef& def) {
  const fs::path& out = def.out;
  const OptionWords& words = def.words;
  auto lock = [&] {
    try {
      return DirectoryLock(out, "another run");
    } catch (const std::invalid_argument& e) {
      throw RunRefused(Refusal::busy, words.prefix + e.what());
    }
  };
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw RunRefused(Refusal::out_not_directory, words.prefix + words.out + " " + out.string() +
                                                     " exists and is not a directory");
  }
  std::optional<DirectoryLock> held;
  if (fs::is_directory(out, ec)) {
    held.emplace(lock());  // before looking inside: no other run may write there meanwhile
    if (!fs::is_empty(out, ec) && !def.force) {
      throw RunRefused(Refusal::out_not_empty,
                       words.prefix + "output directory " + out.string() + " is not empty; " +
                           words.force + " to overwrite its files, or choose another " + words.out);
    }
  }
  check_fits(model, def.outputs, out, words);
  fs::create_directories(out, ec);
  if (ec) {
    throw RunRefused(Refusal::cannot_create, words.prefix + "cannot create output directory " +
                                                 out.string() + ": " + ec.message());
  }
  if (!held) held.emplace(lock());
  if (def.scene_source.empty()) return std::move(*held);
  std::string header = "The effective scene of a run (" + def.origin + ") of " + version_line() +
                       ": " + def.scene_source +
                       (def.overrides.empty() ? std::string(" as it is") : " with");
  for (std::size_t k = 0; k < def.overrides.size(); ++k) {
    header += (k ? ", " : " ") + override_text(def.overrides[k]);
  }
  header += ".\n`ptnsb run scene.yaml` runs it again; its comments are not kept.";
  try {
    write_effective_scene(out / "scene.yaml", def.scene_source, def.overrides, header);
  } catch (const std::exception& e) {
    throw RunRefused(Refusal::cannot_write_scene, words.prefix + e.what());
  }
  return std::move(*held);
}

fs::path default_run_folder(std::string_view scene_name) {
  return fs::path("runs") / safe_file_name(scene_name, "scene");
}

}  // namespace ptnsb::workflow
