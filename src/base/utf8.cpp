#include "ptnsb/base/utf8.hpp"

#include <algorithm>

namespace ptnsb {

std::string well_formed_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char lead = byte(k);
    // The length of the sequence `lead` starts, and the range its second byte must be in.
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;   // no overlong form
      if (lead == 0xED) high = 0x9F;  // no surrogate
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;   // no overlong form
      if (lead == 0xF4) high = 0x8F;  // nothing above U+10FFFF
    }
    bool ok = length > 0 && k + length <= text.size();
    for (std::size_t j = 1; ok && j < length; ++j) {
      const unsigned char next = byte(k + j);
      ok = j == 1 ? next >= low && next <= high : next >= 0x80 && next <= 0xBF;
    }
    if (ok) {
      out.append(text.substr(k, length));
      k += length;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD for the one byte that cannot start a sequence here
      ++k;
    }
  }
  return out;
}

std::string excerpt(std::string_view text, std::size_t max_characters) {
  // A character begins at every byte that is not a continuation byte (10xxxxxx).
  const auto begins = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; };
  std::size_t characters = 0, cut = text.size();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!begins(text[i])) continue;
    if (characters == max_characters) cut = std::min(cut, i);
    ++characters;
  }
  if (characters <= max_characters) return std::string(text);
  return std::string(text.substr(0, cut)) + "... (" + std::to_string(characters) + " characters)";
}

}  // namespace ptnsb
