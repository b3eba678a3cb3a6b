#pragma once
/// POSIX shell quoting, the one place ptnsb turns text into shell words: the command line recorded
/// in summary.json, the sweep's dry-run lines, the sbatch script and GNU parallel's command.
#include <string>
#include <string_view>
#include <vector>

namespace ptnsb {

/// `text` as one POSIX shell word: as it is when it holds only characters no shell treats
/// specially (letters, digits, and @%+=:,./-_), else inside single quotes (a ' as '\'').
std::string shell_quote(std::string_view text);

/// The words shell-quoted and joined by spaces: pasted into a shell, it runs the same command.
std::string shell_line(const std::vector<std::string>& words);

}  // namespace ptnsb
