#pragma once
// The hostile-name corpus: text a scene file, a sweep file or a run folder from someone else can
// put wherever ptnsb copies a name (the scene's and followers' names, --out, sweep names and axis
// values). Every writer that puts such text into a script or a structured file is run over all
// of it in hostile_names_test.cpp, which is where a new writer (the sbatch script, GNU parallel's
// command lines, the viewer's HTML page) gets its test: no command runs, and the output parses.
//
// Each name that could run a command would create kCanary in the current directory of whoever
// ran it, so a test looks for that file.
#include <string>
#include <string_view>
#include <vector>

namespace ptnsb::testing {

/// The file a hostile name creates if a command in it runs.
inline constexpr std::string_view kCanary = "ptnsb_canary";

struct HostileName {
  std::string label;  ///< for test messages
  std::string text;
};

inline const std::vector<HostileName>& hostile_names() {
  using namespace std::string_literals;
  static const std::vector<HostileName> names = {
      {"newline", "x\nsystem \"touch ptnsb_canary\"\n#"},
      {"carriage return", "x\rsystem \"touch ptnsb_canary\"\r#"},
      {"CRLF", "x\r\n!touch ptnsb_canary\r\n"},
      {"single quote", "it's' . system('touch ptnsb_canary') . '"},
      {"double quote", "a\" . system(\"touch ptnsb_canary\") . \""},
      {"backticks", "a`touch ptnsb_canary`b"},
      {"$(...)", "$(touch ptnsb_canary)"},
      {"semicolon", "; touch ptnsb_canary;"},
      {"pipe", "| touch ptnsb_canary"},
      {"dot dot", "../../escaped"},
      {"slash", "/tmp/ptnsb/absolute"},
      {"NUL", "a\0\nsystem \"touch ptnsb_canary\""s},
      {"trailing backslash", "line continues\\"},
      {"placeholders", "{} {.} %s %n @ARG0 $HOME ~"},
      {"leading dash", "-rf --help"},
      {"UTF-8",
       "\xC3\x9C"
       "n"
       "\xC3\xAF"
       "c"
       "\xC3\xB6"
       "d"
       "\xC3\xA9 "
       "\xE2\x9C\x93"},
      {"10 kB", std::string(10240 - 21, 'n') + "`touch ptnsb_canary`"},
      // viewer.html: a name that would close the page's <script> and run its own
      {"script end", "</script><script>document.title='ptnsb_canary'</script><!--"},
      {"line separators",
       "a\xE2\x80\xA8"
       "b\xE2\x80\xA9"
       "c"},
  };
  return names;
}

/// True if `text` can be one component of a path: non-empty, no '/' or NUL, at most NAME_MAX
/// (255) bytes, and not "." or "..".
inline bool is_path_component(std::string_view text) {
  return !text.empty() && text.size() <= 255 && text.find('/') == std::string_view::npos &&
         text.find('\0') == std::string_view::npos && text != "." && text != "..";
}

}  // namespace ptnsb::testing
