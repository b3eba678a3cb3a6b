#include "ptnsb/base/number_format.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace ptnsb {

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

std::string format_number(double value) {
  std::string out;
  append_number(out, value);
  return out;
}

void append_float(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_number_or_float(std::string& out, double value) {
  // The range check first: converting a double outside float's range is undefined behaviour.
  if (std::isfinite(value) && std::abs(value) <= std::numeric_limits<float>::max() &&
      static_cast<double>(static_cast<float>(value)) == value) {
    append_float(out, static_cast<float>(value));
  } else {
    append_number(out, value);
  }
}

}  // namespace ptnsb
