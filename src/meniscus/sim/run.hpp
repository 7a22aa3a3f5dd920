#pragma once
// A whole run: fill the bodies, advance to the end time, and write into one folder
//   diagnostics.csv, frames/NNNNNN.vtu (+ .csv), snapshots/NNNNNN.png, <name>.pvd,
//   case.toml (the resolved case) and summary.json.
// Every file is complete when it appears under its final name; summary.json is written last,
// with "status": "complete" only when the run reached its end time.
#include <filesystem>
#include <string>

#include "meniscus/case/case.hpp"

namespace meniscus {

enum class ProgressMode { kAuto, kTerminal, kLog, kQuiet };

struct RunOptions {
  std::filesystem::path out_dir = "results";
  int threads = 0;  // 0: OpenMP's default
  ProgressMode progress = ProgressMode::kAuto;
};

struct RunResult {
  bool completed = false;
  std::string error;  // empty when completed
  long steps = 0;
  std::size_t particles = 0;
  double wall_seconds = 0.0;
};

// Runs the case. A numerical failure stops the run, is recorded in summary.json and returned;
// I/O failures throw IoError.
RunResult run_case(const Case& c, const RunOptions& options);

}  // namespace meniscus
