// `ptnsb scene NAME`: prints a built-in scene, the starting point for a hand-edited one.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb::app {

int print_scene(const std::string& name) {
  for (const EmbeddedScene& s : embedded_scenes()) {
    if (s.name == name) {
      std::cout << s.yaml;
      return 0;
    }
  }
  std::fprintf(stderr, "ptnsb: no built-in scene '%s'\n", name.c_str());
  return 2;
}

}  // namespace ptnsb::app
