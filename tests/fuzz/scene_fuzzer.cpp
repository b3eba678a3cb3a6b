// libFuzzer target: the scene loader and the pre-run check on arbitrary bytes.
//
// Any input must either compile into a Model that check_model() accepts without crashing, or be
// rejected with a SceneError; anything else (a crash, a sanitizer report, another exception
// escaping) is a bug. Build and run: see docs/fuzzing.md.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ptnsb::Model model = ptnsb::load_scene_text(text, "fuzz.yaml");
    // The check samples the formulas over the run, by default up to kMaxFormulaSamples (200000)
    // times; 2000 keep each input fast (a long run costs no more than a short one) and still
    // exercise the stride and the per-follower budget.
    (void)ptnsb::check_model(model, 2000);
  } catch (const ptnsb::SceneError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
