#pragma once
/// Command-line options with a fixed set of values, parsed through the enum's one name table
/// (base/enum_names.hpp): the help, the parser and the error list the same names.
#include <CLI/CLI.hpp>

#include <span>
#include <string>

#include "ptnsb/base/enum_names.hpp"

namespace ptnsb::app {

/// Adds `--name` setting `value` from its name in `table`; any other text is refused with
/// "expected a, b or c, got 'x'".
template <class Enum>
CLI::Option* add_enum_option(CLI::App* command, const std::string& name, Enum& value,
                             std::span<const EnumName<Enum>> table, const std::string& help) {
  std::string names;
  for (const EnumName<Enum>& entry : table)
    names += (names.empty() ? "" : "|") + std::string(entry.name);
  return command
      ->add_option_function<std::string>(
          name, [&value, table](const std::string& text) { parse_name(table, text, &value); }, help)
      ->type_name(names)
      ->check(CLI::Validator(
          [table](std::string& text) -> std::string {
            Enum parsed{};
            if (parse_name(table, text, &parsed)) return {};
            return "expected " + name_list(table) + ", got '" + text + "'";
          },
          names));
}

}  // namespace ptnsb::app
