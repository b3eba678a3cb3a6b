#pragma once
/// What a run records about how it was asked for: the command line, shell-quoted, and the scene
/// overrides in the order they were given.
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
}

namespace ptnsb::app {

/// argv[0..argc) shell-quoted and joined by spaces: pasted into a shell, it runs the same command.
std::string shell_command_line(int argc, const char* const* argv);

/// The --set, --dt and --duration values of `command` in the order the command line gave them,
/// each as a --set argument: "gamma=6", "dt=5e-4" (--dt 5e-4), "duration=2" (--duration 2), the
/// values' text as typed.
std::vector<std::string> overrides_in_order(const CLI::App& command);

}  // namespace ptnsb::app
