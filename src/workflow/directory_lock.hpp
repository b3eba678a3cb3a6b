#pragma once
// One process per output directory: `ptnsb run` holds a lock on its --out for the whole run, and
// a local sweep one on its directory, so that two writers never mix their files in one folder.
#include <filesystem>
#include <string>

namespace ptnsb::workflow {

/// An exclusive flock(2) on `path` (a directory, or a lock file that is created), held until
/// destruction. The kernel lets go of it when the process ends, however it ends.
class DirectoryLock {
 public:
  /// Throws std::invalid_argument when another process holds it: "<who> is running in <dir>
  /// (process <pid>, <its command line>)", `who` naming the kind of writer.
  DirectoryLock(const std::filesystem::path& path, const std::string& who);
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace ptnsb::workflow
