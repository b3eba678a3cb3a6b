#pragma once
/// How the run banner, summary.json's `scene_label` and the video's overlay name a scene.
#include <span>
#include <string>
#include <string_view>

namespace ptnsb {

/// The scene's name, then the overrides as given in parentheses: "paper", "paper (gamma=6,
/// dt=5e-4)". The name itself never changes with overrides: it is the scene's `name`, which the
/// run folder's scene.yaml keeps, and the label says what was changed on the command line.
inline std::string scene_label(std::string_view name, std::span<const std::string> overrides) {
  std::string label(name);
  for (std::size_t k = 0; k < overrides.size(); ++k) {
    label += (k == 0 ? " (" : ", ") + overrides[k];
  }
  return overrides.empty() ? label : label + ")";
}

}  // namespace ptnsb
