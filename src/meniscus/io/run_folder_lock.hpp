#pragma once
// One run at a time in an output folder. Two runs writing the same diagnostics.csv and
// checkpoints would interleave their rows and leave a folder that is neither run. The lock is
// flock(2) on DIR/.meniscus.lock, held while the object lives; the kernel drops it when the
// process ends however it ends, so a killed run leaves no stale lock and can be resumed.
#include <filesystem>

namespace meniscus {

class RunFolderLock {
 public:
  // Locks `dir` (an existing folder). IoError naming the folder when another process holds it
  // (with that process's id, which the lock file records) or the lock file cannot be made.
  explicit RunFolderLock(const std::filesystem::path& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

  static constexpr const char* kFileName = ".meniscus.lock";

 private:
  int fd_ = -1;
};

}  // namespace meniscus
