#pragma once
/// Whole-file outputs are written to a temporary file beside the target and renamed over it, so a
/// reader never sees half a file and a failed write never destroys the previous version. Every
/// writer of a whole file (summary, contacts, figures, PNG frames, the video) goes through here.
#include <filesystem>
#include <string>
#include <string_view>

namespace ptnsb {

/// The temporary a whole-file write of `path` goes through: `path` + ".tmp", in the same directory
/// (so the rename stays on one file system and is atomic).
std::filesystem::path temporary_path(const std::filesystem::path& path);

/// Renames `temporary` over `path`. Returns "" on success, else a message naming both paths and
/// the system's reason; the temporary is removed then, so a failed write leaves no litter.
std::string rename_into_place(const std::filesystem::path& temporary,
                              const std::filesystem::path& path);

/// Writes `content` to `path` atomically; throws std::runtime_error naming the path and the
/// system's reason (e.g. "No space left on device") on failure. Neither `path` nor its temporary
/// is followed if it is a symbolic link: the link is replaced, the file it points to untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace ptnsb
