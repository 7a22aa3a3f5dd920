#pragma once
// summary.json: what ran, how long it took and how well it conserved, with provenance
// (version, git revision, build type) so a result can be traced to the code that made it.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace meniscus {

struct RunSummary {
  std::string case_name;
  std::string source;  // the case file the run was read from
  int dimension = 0;
  std::size_t particles = 0;
  long steps = 0;
  double simulated_time = 0.0;  // s
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  int threads = 0;
  std::size_t peak_rss_bytes = 0;
  double mass_drift = 0.0;                          // relative, (M - M0) / M0
  double volume_drift = 0.0;                        // relative
  nlohmann::json extra = nlohmann::json::object();  // merged at top level
};

// The JSON object written by write_summary_json. `extra` must be an object (or null) whose
// keys differ from the standard ones; otherwise std::invalid_argument naming the key, because
// silently dropping or overwriting a measured value would misreport the run.
// Non-finite numbers become null (JSON has no NaN).
nlohmann::json summary_json(const RunSummary& summary);

// Pretty-printed (2-space indent), written atomically; IoError on failure.
void write_summary_json(const std::filesystem::path& path, const RunSummary& summary);

}  // namespace meniscus
