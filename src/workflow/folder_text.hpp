#pragma once
// Reading the small text files of run folders and sweep directories (manifests, markers,
// summaries, logs): base/text_file.hpp's bounded reader with one limit for all of them. (Named
// for what it reads, so that it is not mistaken for base/text_file.hpp, which it wraps.)
#include <cstddef>
#include <filesystem>
#include <string>

namespace ptnsb::workflow {

/// The largest file these readers take: a summary.json of a 100k-follower run is ~10 MB.
inline constexpr std::size_t kMaxTextFileBytes = 64u << 20;

/// The whole file; throws TextFileError (a std::runtime_error) naming the path and the reason
/// (missing, not a regular file, larger than kMaxTextFileBytes, unreadable).
std::string read_text(const std::filesystem::path& path);

/// The same, but "" for a file that does not exist; every other problem still throws.
std::string read_text_or_empty(const std::filesystem::path& path);

}  // namespace ptnsb::workflow
