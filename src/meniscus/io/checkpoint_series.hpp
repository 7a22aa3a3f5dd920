#pragma once
// The checkpoints of one run: DIR/checkpoints/step_NNNNNNNNNNNN.checkpoint, each written
// atomically (temporary, fsync, rename), the newest K kept.
#include <filesystem>
#include <string>
#include <vector>

#include "meniscus/io/checkpoint.hpp"

namespace meniscus {

class CheckpointSeries {
 public:
  CheckpointSeries(std::filesystem::path folder, int keep);

  // Writes the checkpoint of `step` into the folder (which must exist), then deletes all but the
  // newest `keep`. IoError on failure (an older checkpoint is then still there).
  std::filesystem::path write(const Checkpoint& checkpoint, long step) const;

  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  int keep_;
};

// The checkpoint files in `folder`, newest (highest step) first. Other files are ignored.
std::vector<std::filesystem::path> checkpoint_files(const std::filesystem::path& folder);

struct FoundCheckpoint {
  Checkpoint checkpoint;
  std::filesystem::path path;
  std::vector<std::string> refused;  // "FILE: reason" of each newer one that failed to verify
};

// The newest checkpoint in `folder` that verifies; newer ones that do not are skipped and
// named in `refused`. CheckpointError if there is none.
FoundCheckpoint newest_valid_checkpoint(const std::filesystem::path& folder);

// Reads and verifies one file (CheckpointError names it; IoError if it cannot be read).
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace meniscus
