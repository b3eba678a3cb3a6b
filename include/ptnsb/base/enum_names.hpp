#pragma once
/// One table per enum maps its values to the names used in scenes, JSON and messages, so that
/// printing and parsing an enum cannot disagree and no hand-written switch repeats the names.
///
///     inline constexpr EnumName<SignMode> kSignModeNames[] = {{SignMode::sign, "sign"}, ...};
///     to_name(kSignModeNames, mode);               // "sign"
///     parse_name(kSignModeNames, "implicit", &m);  // true
#include <span>
#include <string>
#include <string_view>

namespace ptnsb {

template <class Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

/// The name of `value`; the first entry's name if `value` is not in the table.
template <class Enum>
constexpr std::string_view to_name(std::span<const EnumName<Enum>> table, Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return table.front().name;
}

/// Sets *value to the entry named `text`; false (and *value untouched) if there is none.
template <class Enum>
constexpr bool parse_name(std::span<const EnumName<Enum>> table, std::string_view text,
                          Enum* value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.name == text) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

/// "a, b or c": the names, for a message that says what was expected.
template <class Enum>
std::string name_list(std::span<const EnumName<Enum>> table) {
  std::string out;
  for (std::size_t k = 0; k < table.size(); ++k) {
    if (k > 0) out += k + 1 == table.size() ? " or " : ", ";
    out += table[k].name;
  }
  return out;
}

}  // namespace ptnsb
