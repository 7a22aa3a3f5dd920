#pragma once
// Crash-safe output. Every result file is written to PATH.tmp and renamed over PATH only when
// complete, so a reader (ParaView, a resume, a plot script) never sees a truncated file under the
// final name, even if the disk fills or the run is killed mid-write.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace meniscus {

// A failed file operation: names the path and the operating system's reason,
// e.g. "cannot write out/frame_000010.vtu: No space left on device".
class IoError : public std::runtime_error {
 public:
  IoError(std::filesystem::path path, std::string reason, std::string_view action = "write");
  const std::filesystem::path& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path path_;
  std::string reason_;
};

// Writes `bytes` to PATH.tmp, checks every write, fsyncs, renames over `path` and fsyncs the
// folder. On any failure the temporary is removed and IoError is thrown; an older file under
// `path` is then left untouched.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// The temporary file write_file_atomically is writing at this moment, or nullptr. Read from a
// signal handler (a fixed buffer behind an atomic flag, so async-signal-safe) that ends the
// process at once: it unlinks the temporary first, so not even a temporary is left behind.
const char* temporary_in_progress();

// The temporary name write_file_atomically uses (exposed so tests can check it is cleaned up).
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

// A file grown row by row (diagnostics.csv). Unbuffered: each append() is one write(2) on an
// O_APPEND descriptor, so every row is in the kernel when append() returns and survives a kill
// of this process (not of the machine: no fsync). A write that fails or stops short (full disk,
// file-size limit) is cut back off with ftruncate, so the file only ever holds whole appends.
class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);  // opens for append, creating it; IoError
  ~AppendFile();
  AppendFile(AppendFile&& other) noexcept;
  AppendFile& operator=(AppendFile&& other) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // All of `bytes` or nothing: IoError (the file back at its length before the call) otherwise.
  // Checks first as flush() does.
  void append(std::string_view bytes);
  // Nothing is buffered; checks the file is open and still has a name (IoError "No such file or
  // directory" when it, or its folder, was removed while open: appends would go nowhere).
  void flush();
  // Closes; IoError if close() reports one. The destructor closes too but cannot report.
  void close();

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::int64_t length_ = 0;  // bytes in the file after the last whole append
};

}  // namespace meniscus
