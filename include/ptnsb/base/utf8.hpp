#pragma once
/// Text from outside (a run's log line, a summary someone else wrote) may be ill-formed UTF-8;
/// the files ptnsb writes (CSV, JSON) must stay readable as UTF-8 all the same.
#include <string>
#include <string_view>

namespace ptnsb {

/// `text` with every byte that is not part of a well-formed UTF-8 sequence (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF) replaced by U+FFFD.
std::string well_formed_utf8(std::string_view text);

}  // namespace ptnsb
