#pragma once
/// The version of this build of ptnsb, and the git commit it was built from.
#include <string_view>

namespace ptnsb {

/// The project's version, "MAJOR.MINOR.PATCH" (CMakeLists.txt `project(... VERSION ...)`).
std::string_view version();

/// The git commit this build was made from: 40 hex digits, with "-dirty" appended when the tree
/// had uncommitted changes; empty when the sources were not a git checkout. Refreshed on every
/// build, not only at configure time, so it never names an older commit than the one built.
std::string_view git_commit();

/// "ptnsb 0.1.0 (commit 0123abc...)" or "ptnsb 0.1.0" without git: what `ptnsb --version` prints.
std::string version_line();

}  // namespace ptnsb
