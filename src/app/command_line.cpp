#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <map>

#include "ptnsb/base/shell_quote.hpp"

namespace ptnsb::app {

std::string shell_command_line(int argc, const char* const* argv) {
  return shell_line(std::vector<std::string>(argv, argv + argc));
}

std::vector<std::string> overrides_in_order(const CLI::App& command) {
  // parse_order() lists an option once per value it took, in command-line order.
  const std::map<std::string, std::string> prefixes = {
      {"--set", ""}, {"--dt", "dt="}, {"--duration", "duration="}};
  std::map<const CLI::Option*, std::size_t> used;
  std::vector<std::string> out;
  for (const CLI::Option* option : command.parse_order()) {
    const auto prefix = prefixes.find(option->get_name());
    if (prefix == prefixes.end()) continue;
    const std::size_t k = used[option]++;
    if (k < option->results().size()) out.push_back(prefix->second + option->results()[k]);
  }
  return out;
}

}  // namespace ptnsb::app
