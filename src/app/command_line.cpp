#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <map>

namespace ptnsb::app {

std::string shell_quote(std::string_view text) {
  const std::string_view safe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789@%+=:,./-_";
  if (!text.empty() && text.find_first_not_of(safe) == std::string_view::npos) {
    return std::string(text);
  }
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string shell_command_line(int argc, const char* const* argv) {
  std::string out;
  for (int k = 0; k < argc; ++k) out += (k ? " " : "") + shell_quote(argv[k]);
  return out;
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
