#include "meniscus/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace meniscus {
namespace {

std::string errno_text(int error) { return std::generic_category().message(error); }

// Closes a descriptor on every path out of write_file_atomically.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  // Returns 0 or the errno of close(); close errors can be the first sign of a full disk (NFS).
  int close() {
    const int fd = std::exchange(fd_, -1);
    return ::close(fd) == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// Returns 0 or errno; retries short writes and EINTR. `written` gets the bytes that made it.
int write_all(int fd, std::string_view bytes, std::size_t* written = nullptr) {
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  if (written != nullptr) *written = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;  // no progress and no reason: do not spin
    data += n;
    left -= static_cast<std::size_t>(n);
    if (written != nullptr) *written += static_cast<std::size_t>(n);
  }
  return 0;
}

// temporary_in_progress(): the path in a buffer that is never reallocated.
char g_temporary[4096];
std::atomic<bool> g_temporary_set{false};

// Publishes the temporary for the duration of one write (nothing if the path does not fit).
class TemporaryInProgress {
 public:
  explicit TemporaryInProgress(const std::filesystem::path& tmp) {
    const std::string& s = tmp.native();
    if (s.size() < sizeof g_temporary) {
      std::memcpy(g_temporary, s.c_str(), s.size() + 1);
      g_temporary_set.store(true);
    }
  }
  ~TemporaryInProgress() { g_temporary_set.store(false); }
  TemporaryInProgress(const TemporaryInProgress&) = delete;
  TemporaryInProgress& operator=(const TemporaryInProgress&) = delete;
};

std::filesystem::path folder_of(const std::filesystem::path& path) {
  const std::filesystem::path parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace

IoError::IoError(std::filesystem::path path, std::string reason, std::string_view action)
    : std::runtime_error("cannot " + std::string(action) + " " + path.string() + ": " + reason),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  return tmp;
}

const char* temporary_in_progress() { return g_temporary_set.load() ? g_temporary : nullptr; }

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path tmp = temporary_path_for(path);
  const TemporaryInProgress published(tmp);
  Descriptor fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) throw IoError(path, errno_text(errno));

  int error = write_all(fd.get(), bytes);
  // fsync before rename: otherwise a power loss can leave the new name pointing at empty blocks.
  if (error == 0 && ::fsync(fd.get()) != 0) error = errno;
  const int close_error = fd.close();
  if (error == 0) error = close_error;
  if (error == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw IoError(path, errno_text(error));
  }

  // Make the rename itself durable. The data is complete under its final name already, so a
  // folder that cannot be fsynced (EINVAL on some file systems) is not an error.
  Descriptor dir(::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() >= 0 && ::fsync(dir.get()) != 0 && errno != EINVAL && errno != EROFS) {
    throw IoError(path, errno_text(errno));
  }
}

AppendFile::AppendFile(std::filesystem::path path) : path_(std::move(path)) {
  // O_CLOEXEC, so child processes do not inherit it.
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path_, errno_text(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int error = errno;
    ::close(std::exchange(fd_, -1));
    throw IoError(path_, errno_text(error));
  }
  length_ = st.st_size;
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

AppendFile::AppendFile(AppendFile&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      length_(other.length_) {}

AppendFile& AppendFile::operator=(AppendFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    length_ = other.length_;
  }
  return *this;
}

void AppendFile::append(std::string_view bytes) {
  flush();  // a removed file would take rows without complaint
  std::size_t written = 0;
  const int error = write_all(fd_, bytes, &written);
  if (error == 0) {
    length_ += static_cast<std::int64_t>(bytes.size());
    return;
  }
  std::string reason = errno_text(error);
  // Part of the row reached the file: cut it off, so that readers never see half a row.
  if (written > 0 && ::ftruncate(fd_, static_cast<off_t>(length_)) != 0) {
    reason += " (and the partial row could not be removed: " + errno_text(errno) + ")";
  }
  throw IoError(path_, reason);
}

void AppendFile::flush() {
  if (fd_ < 0) throw IoError(path_, "file is closed");
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw IoError(path_, errno_text(errno));
  if (st.st_nlink == 0) throw IoError(path_, errno_text(ENOENT));
}

void AppendFile::close() {
  if (fd_ < 0) return;
  // No retry on EINTR: Linux has released the descriptor by then.
  if (::close(std::exchange(fd_, -1)) != 0) throw IoError(path_, errno_text(errno));
}

}  // namespace meniscus
