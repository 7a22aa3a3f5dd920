#include "meniscus/io/run_folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {

RunFolderLock::RunFolderLock(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kFileName;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(file, std::strerror(errno), "create");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::string holder;
    char text[32] = {};
    if (::pread(fd_, text, sizeof text - 1, 0) > 0) holder = std::string(" (process ") + text + ")";
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw IoError(dir,
                    "another meniscus run is writing into this folder" + holder +
                        "; wait for it to end or stop it first",
                    "use");
    }
    throw IoError(file, std::strerror(error), "lock");
  }
  // Who holds it, for the message above; the lock does not depend on it.
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace meniscus
