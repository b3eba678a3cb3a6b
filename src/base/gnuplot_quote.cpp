#include "ptnsb/base/gnuplot_quote.hpp"

namespace ptnsb {

std::string gnuplot_quote(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '\'';
  for (const char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n' || c == '\r' || c == '\0') {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

}  // namespace ptnsb
