#pragma once
/// Writing into a folder that may come from someone else (a run folder, a sweep directory).
///
/// A folder shared by a colleague or unpacked from an archive can hold symbolic links where ptnsb
/// writes: `video.mp4.tmp -> ~/thesis.tex`, `plots -> ~/.ssh`. Every file ptnsb, gnuplot or ffmpeg
/// creates in such a folder goes through the functions here, so that no write ever follows a link:
///
/// - a folder ptnsb writes into is made if absent and refused if it is a symbolic link
///   (`ensure_output_directory`): nothing is followed on the way;
/// - a file ptnsb writes itself is created new (`create_fresh_file`): whatever is at its name is
///   removed first (a link, not what it points to) and the name is opened with
///   O_CREAT | O_EXCL | O_NOFOLLOW, which never follows a link at the last component;
/// - a file a child program writes by name (gnuplot's figures, ffmpeg's video) is written in a
///   `PrivateDirectory`: a folder ptnsb has just made with mkdtemp (mode 0700, a random name), in
///   which nobody can have planted anything, and renamed into place from there. rename(2)
///   replaces a link at the destination; it never writes through it.
///
/// A live attacker swapping files while ptnsb writes is outside this model (docs/security.md).
#include <filesystem>
#include <string>
#include <string_view>

namespace ptnsb {

/// Makes `directory` (and its parents) if absent; throws std::runtime_error if it is a symbolic
/// link or not a directory, naming `what` (e.g. "figures") and what was expected.
void ensure_output_directory(const std::filesystem::path& directory, std::string_view what);

/// Removes whatever is at `path` (a planted link, a stale file; never what a link points to) and
/// creates it new for writing: O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode 0644, plus
/// O_APPEND if `append` (then an existing regular file is kept and appended to, a link is
/// replaced). Returns the descriptor; throws std::runtime_error naming the path and the reason.
int create_fresh_file(const std::filesystem::path& path, bool append = false);

/// A folder made by ptnsb inside `parent` for files that a child program writes by name. Its name
/// is `.ptnsb-<what>-XXXXXX` (mkdtemp), so that an interrupted run's litter says whose it is; it
/// is removed with everything still in it when this object goes.
class PrivateDirectory {
 public:
  /// Throws std::runtime_error if the folder cannot be made (the reason from the system).
  PrivateDirectory(const std::filesystem::path& parent, std::string_view what);
  ~PrivateDirectory();
  PrivateDirectory(const PrivateDirectory&) = delete;
  PrivateDirectory& operator=(const PrivateDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// `path() / name`.
  std::filesystem::path operator/(std::string_view name) const { return path_ / name; }
  /// Renames `name` from this folder to `destination`, replacing what is there (a link included,
  /// never followed). Returns "" on success, else a message naming both paths and the reason.
  std::string move_out(std::string_view name, const std::filesystem::path& destination) const;

 private:
  std::filesystem::path path_;
};

}  // namespace ptnsb
