#pragma once
/// Names from someone else's file (a scene's or a sweep's `name`, a sweep's axis) used as a file
/// name or a one-line label: one filter, so that no such name can leave the folder it is meant
/// for, hide a control character or start a new line in a script.
#include <string>
#include <string_view>

namespace ptnsb {

/// `text` as one safe path component: letters, digits, '-', '_' and inner '.' are kept, every
/// other byte (and a leading or trailing '.') becomes '_', at most 100 of them; `fallback` when
/// nothing is left. "../../x" -> "_._.._x", ".." -> "__", "a\nb" -> "a_b".
std::string safe_file_name(std::string_view text, std::string_view fallback);

}  // namespace ptnsb
