#pragma once
/// Whole-file outputs are written to a temporary file beside the target and renamed over it, so a
/// reader never sees half a file and a failed write never destroys the previous version.
#include <filesystem>
#include <string_view>

namespace ptnsb {

/// Writes `content` to `path` atomically; throws std::runtime_error naming the path and the
/// system's reason (e.g. "No space left on device") on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace ptnsb
