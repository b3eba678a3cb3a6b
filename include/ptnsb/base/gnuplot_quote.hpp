#pragma once
/// The one way user text enters a gnuplot script: as a single-quoted gnuplot string literal.
///
/// Inside '...' gnuplot expands nothing: no backticks (which run a shell command inside "..."),
/// no `@macro`, no backslash escapes; the only special character is ' itself, written ''. What a
/// literal cannot hold is a line break: gnuplot reads its script line by line, so a newline (or
/// a carriage return, or a NUL, which ends the C string gnuplot reads) would end the command and
/// start a new one (`system "..."`). Those are replaced, so the text stays one literal.
#include <string>
#include <string_view>

namespace ptnsb {

/// `text` as a gnuplot single-quoted string literal, quotes included: `it's` -> `'it''s'`.
/// LF, CR and NUL become a space each, so the literal is always on one line; every other byte
/// (backticks, `$(...)`, `;`, `|`, `"`, `\`, `@`, UTF-8) is kept as it is and stays text.
std::string gnuplot_quote(std::string_view text);

}  // namespace ptnsb
