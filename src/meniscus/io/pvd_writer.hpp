#pragma once
// ParaView time series (.pvd): a Collection listing every frame with its time. Rewritten
// atomically after each frame, so it only ever names frames that are complete on disk.
#include <filesystem>
#include <string>
#include <vector>

namespace meniscus {

struct PvdEntry {
  double time = 0.0;  // simulated seconds
  std::string file;   // relative to the .pvd's folder, '/'-separated
};

class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path pvd_path);

  void add(double time, const std::string& relative_file);
  // Forgets frames later than `time`: a run resumed from a checkpoint rewrites them.
  void drop_after(double time);
  void write() const;  // atomic; IoError on failure

  const std::vector<PvdEntry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

  // The collection file write() produces.
  std::string document() const;
  // Reads a .pvd written by write(); tolerant of whitespace and attribute order, not a general
  // XML parser. IoError (action "read") if the file cannot be read or an entry is malformed.
  static PvdSeries read(const std::filesystem::path& pvd_path);

 private:
  std::filesystem::path path_;
  std::vector<PvdEntry> entries_;
};

}  // namespace meniscus
