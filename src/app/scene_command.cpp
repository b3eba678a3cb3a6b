// `ptnsb scene NAME`: prints a shipped scene, the starting point for a hand-edited one;
// `ptnsb scene --list` lists them.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

int print_scene(const std::string& name) {
  if (const EmbeddedScene* scene = find_embedded_scene(name)) {
    std::cout << scene->yaml;
    return 0;
  }
  std::fprintf(stderr, "ptnsb: scene: '%s' is %s\n", name.c_str(),
               unknown_scene_message(name).c_str());
  return 2;
}

int list_scenes() {
  std::size_t width = 0;
  for (const EmbeddedScene& s : embedded_scenes()) width = std::max(width, s.name.size());
  for (const EmbeddedScene& s : embedded_scenes()) {
    std::cout << s.name << std::string(width + 2 - s.name.size(), ' ') << scene_description(s.yaml)
              << "\n";
  }
  return 0;
}

}  // namespace ptnsb::app
