#pragma once
/// Integers read from JSON files of someone else's run folders, checked. nlohmann's get<int>()
/// converts a floating-point value by a cast, which is undefined beyond the type's range (3.4e38
/// as an exit code, found by the sweep fuzzer).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

namespace ptnsb::workflow {

/// `j` as an integer when it is a JSON integer (signed or unsigned) within [lo, hi]; otherwise
/// nullopt (a float, a string, or out of range).
inline std::optional<std::int64_t> json_integer(const nlohmann::json& j, std::int64_t lo,
                                                std::int64_t hi) {
  if (j.is_number_unsigned()) {
    const std::uint64_t v = j.get<std::uint64_t>();
    if (hi < 0 || v > static_cast<std::uint64_t>(hi)) return std::nullopt;
    const auto s = static_cast<std::int64_t>(v);
    return s >= lo ? std::optional<std::int64_t>(s) : std::nullopt;
  }
  if (!j.is_number_integer()) return std::nullopt;
  const std::int64_t v = j.get<std::int64_t>();
  if (v < lo || v > hi) return std::nullopt;
  return v;
}

}  // namespace ptnsb::workflow
