#pragma once
/// Text from outside (a run's log line, a summary someone else wrote) may be ill-formed UTF-8;
/// the files ptnsb writes (CSV, JSON) must stay readable as UTF-8 all the same.
#include <cstddef>
#include <string>
#include <string_view>

namespace ptnsb {

/// `text` with every byte that is not part of a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF) replaced by U+FFFD.
std::string well_formed_utf8(std::string_view text);

/// How much of someone else's text an error message echoes (excerpt()).
inline constexpr std::size_t kMaxEchoedCharacters = 200;

/// `text` as an error message echoes it: whole when it has at most `max_characters` characters
/// (UTF-8 code points), else its first `max_characters` and "... (N characters)", so that a
/// 100 kB formula does not fill the terminal. A multi-byte character is never cut.
std::string excerpt(std::string_view text, std::size_t max_characters = kMaxEchoedCharacters);

}  // namespace ptnsb
