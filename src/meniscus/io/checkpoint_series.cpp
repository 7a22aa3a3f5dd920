#include "meniscus/io/checkpoint_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
constexpr std::string_view kPrefix = "step_";
constexpr std::string_view kSuffix = ".checkpoint";

// The step in a checkpoint's name, or -1 for any other file.
long step_of(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.size() <= kPrefix.size() + kSuffix.size() || !name.starts_with(kPrefix) ||
      !name.ends_with(kSuffix)) {
    return -1;
  }
  const std::string digits = name.substr(kPrefix.size(), name.size() - kPrefix.size() - kSuffix.size());
  if (digits.size() > 15 || !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    return -1;
  }
  return std::stol(digits);
}

}  // namespace

CheckpointSeries::CheckpointSeries(fs::path folder, int keep) : folder_(std::move(folder)), keep_(keep) {}

fs::path CheckpointSeries::write(const Checkpoint& checkpoint, long step) const {
  // The folder is not created here: if the run's folder has vanished, the write must fail, not
  // quietly rebuild part of it.
  std::error_code ec;
  const fs::path file = folder_ / fmt::format("{}{:012d}{}", kPrefix, step, kSuffix);
  write_file_atomically(file, encode_checkpoint(checkpoint));
  // Only once the new one is on disk: a failure above leaves the older ones.
  const std::vector<fs::path> files = checkpoint_files(folder_);
  for (std::size_t k = static_cast<std::size_t>(std::max(keep_, 1)); k < files.size(); ++k) {
    fs::remove(files[k], ec);
  }
  return file;
}

std::vector<fs::path> checkpoint_files(const fs::path& folder) {
  std::vector<std::pair<long, fs::path>> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const long step = step_of(it->path());
    if (step >= 0) found.emplace_back(step, it->path());
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> files;
  for (auto& [step, path] : found) files.push_back(std::move(path));
  return files;
}

Checkpoint read_checkpoint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, std::strerror(errno), "read");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(file, std::strerror(errno), "read");
  return decode_checkpoint(bytes, file.string());
}

FoundCheckpoint newest_valid_checkpoint(const fs::path& folder) {
  FoundCheckpoint found;
  const std::vector<fs::path> files = checkpoint_files(folder);
  for (const fs::path& file : files) {
    try {
      found.checkpoint = read_checkpoint(file);
      found.path = file;
      return found;
    } catch (const CheckpointError& e) {
      found.refused.emplace_back(e.what());
    } catch (const IoError& e) {
      found.refused.emplace_back(e.what());
    }
  }
  std::string reason = files.empty() ? "no checkpoint files (step_*.checkpoint)" : "no checkpoint verifies";
  for (const std::string& r : found.refused) reason += "\n  refused " + r;
  throw CheckpointError(folder.string(), reason);
}

}  // namespace meniscus
