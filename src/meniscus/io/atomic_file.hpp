#pragma once
// Crash-safe output. Every result file is written to PATH.tmp and renamed over PATH only when
// complete, so a reader (ParaView, a resume, a plot script) never sees a truncated file under the
// final name, even if the disk fills or the run is killed mid-write.
#include <cstdio>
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

// The temporary name write_file_atomically uses (exposed so tests can check it is cleaned up).
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

// A file grown row by row (diagnostics.csv). Append-only, so a crash loses at most the rows not
// yet flushed; writing whole rows per append() is the caller's job.
class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);  // opens for append, creating it; IoError
  ~AppendFile();
  AppendFile(AppendFile&& other) noexcept;
  AppendFile& operator=(AppendFile&& other) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void append(std::string_view bytes);  // IoError on a short write
  // Hands buffered rows to the kernel (fflush, no fsync: cheap enough to call every row, and
  // the rows survive a crash of this process, if not of the machine).
  void flush();
  // Flushes and closes; IoError if the last buffered bytes could not be written. The destructor
  // closes too but cannot report.
  void close();

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

}  // namespace meniscus
