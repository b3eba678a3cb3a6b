#pragma once
/// The machine a process runs on, as the sweep directory records it (partial run names, runs.log,
/// sweep-run.json): one definition, so that the writer and the reader of a name agree.
#include <string>

namespace ptnsb {

/// gethostname(2), or "unknown" when it fails.
std::string hostname();

}  // namespace ptnsb
