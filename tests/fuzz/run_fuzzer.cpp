// libFuzzer target: the whole front end of `ptnsb run`, from bytes to a bounded closed loop.
//
// Input framing: any number of leading lines "--set KEY=VALUE" (each one parsed as the command line
// does, with parse_override), then the scene text; an input without such lines is a plain scene, so
// scene files are seeds as they are. Every input must be rejected with a SceneError, or load, pass
// or fail check_model, and, when the check finds no error, run on the real Box2D plant for at most
// 64 followers and 200 steps without a sanitizer report and without a non-finite command u_i (a
// NaN or infinity there is a bug: the check and the run's own input check exist to stop it first).
// Build and run: see docs/fuzzing.md.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/base/number_format.hpp"
#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/plant/box2d_simulation.hpp"
#include "ptnsb/scene/scene.hpp"

namespace {

constexpr int kMaxFollowers = 64;
constexpr long kMaxSteps = 200;
// The check samples each formula at most this often (a run is at most 200 steps anyway): 200000
// samples, the default, would cost a tenth of a second per input.
constexpr long kCheckSamples = 2000;

// Aborts on the first non-finite command: libFuzzer reports it as a crash with the input.
struct FiniteCommands : ptnsb::Monitor {
  std::string on_step(const ptnsb::Snapshot& s) override {
    for (int i = 0; i < s.model.follower_count(); ++i) {
      const ptnsb::Vec2& u = s.commands[i].input;
      if (!std::isfinite(u.x()) || !std::isfinite(u.y())) {
        std::fprintf(stderr, "run_fuzzer: non-finite u_%d = (%g, %g) at step %ld (t = %g)\n", i + 1,
                     u.x(), u.y(), s.state.step, s.state.time);
        std::abort();
      }
    }
    return {};
  }
};

bool passes_check(const ptnsb::Model& model) {
  for (const ptnsb::Finding& f : ptnsb::check_model(model, kCheckSamples)) {
    if (f.severity == ptnsb::Severity::error) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<ptnsb::Override> overrides;
  try {
    constexpr std::string_view kSet = "--set ";
    while (text.starts_with(kSet)) {
      const std::size_t end = text.find('\n');
      const std::string_view line = text.substr(kSet.size(), end - kSet.size());
      overrides.push_back(ptnsb::parse_override(line));
      text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    }
    ptnsb::Model model = ptnsb::load_scene_text(text, "fuzz.yaml", overrides);
    if (model.follower_count() > kMaxFollowers) return 0;
    if (model.step_count() > kMaxSteps) {
      // Shortened the way a user would: one more --set, through the same loader.
      std::string duration;
      ptnsb::append_number(duration, static_cast<double>(kMaxSteps) * model.dt);
      overrides.push_back({"time.duration", duration});
      model = ptnsb::load_scene_text(text, "fuzz.yaml", overrides);
      if (model.step_count() > kMaxSteps) return 0;  // 200 dt rounds up: not worth a second try
    }
    if (!passes_check(model)) return 0;
    FiniteCommands finite;
    ptnsb::Monitor* monitors[] = {&finite};
    (void)ptnsb::run_simulation(model, monitors);
  } catch (const ptnsb::SceneError&) {
    // Rejected with a message, as `ptnsb run` would: exit status 2.
  }
  return 0;
}
