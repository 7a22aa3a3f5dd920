#pragma once
// A whole run: fill the bodies, advance to the end time, and write into one folder
//   diagnostics.csv, frames/NNNNNN.vtu (+ .csv), snapshots/NNNNNN.png, <name>.pvd,
//   case.toml (the resolved case) and summary.json.
// Every file is complete when it appears under its final name; summary.json is written last,
// with "status": "complete" only when the run reached its end time.
#include <filesystem>
#include <string>
#include <vector>

#include "meniscus/case/case.hpp"

namespace meniscus {

enum class ProgressMode { kAuto, kTerminal, kLog, kQuiet };

struct RunOptions {
  std::filesystem::path out_dir = "results";
  int threads = 0;  // 0: OpenMP's default
  ProgressMode progress = ProgressMode::kAuto;
};

struct RunResult {
  bool completed = false;  // reached time.end or time.max_steps
  std::string error;       // empty when completed
  int stop_signal = 0;     // the SIGINT / SIGTERM that stopped it, or 0
  std::filesystem::path checkpoint;  // written as the run stopped, or empty
  long steps = 0;          // step count reached (counted from the original start)
  long steps_this_run = 0; // steps taken by this process (fewer after --resume)
  std::size_t particles = 0;
  double wall_seconds = 0.0;
};

// Runs the case. A numerical failure stops the run, is recorded in summary.json and returned,
// with the last good state in last_good_state.vtu and a checkpoint. SIGINT / SIGTERM stop it
// after the current step with a checkpoint (a second signal exits at once). With
// output.checkpoint_every > 0, checkpoints are written on that schedule into DIR/checkpoints.
// I/O failures throw IoError.
RunResult run_case(const Case& c, const RunOptions& options);

// Continues the run in options.out_dir from its newest checkpoint that verifies, appending to
// its diagnostics.csv and .pvd (rows and frames after the checkpoint are written again): the
// result is bitwise the uninterrupted run's at the same thread count. `overrides` may change
// time.end, time.max_steps, time.dt_min, domain.* and output.* only (CaseError
// otherwise). CheckpointError if no
// checkpoint verifies.
RunResult resume_run(const std::vector<std::string>& overrides, const RunOptions& options);

// Starts a new run in options.out_dir from a checkpoint of another run, with `overrides` applied
// to its resolved case: to try a change of method from the middle of a long run without
// re-running its start. `source` is a checkpoint file, or a run folder (its newest valid
// checkpoint). Any key may change except dimension, discretization.spacing, fluid.density and
// the bodies (the particles are the checkpoint's). The source's diagnostics rows and frames up
// to the checkpoint are copied, the state is re-evaluated with the new settings (and the fixed
// time step recomputed), a checkpoint of that start is written, and summary.json records
// "branched_from". The source folder is only read. CaseError / CheckpointError / IoError.
RunResult branch_run(const std::filesystem::path& source, const std::vector<std::string>& overrides,
                     const RunOptions& options);

}  // namespace meniscus
