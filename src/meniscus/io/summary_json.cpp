#include "meniscus/io/summary_json.hpp"

#include <stdexcept>

#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {

nlohmann::json summary_json(const RunSummary& s) {
  nlohmann::json j = {
      {"case_name", s.case_name},
      {"source", s.source},
      {"dimension", s.dimension},
      {"particles", s.particles},
      {"steps", s.steps},
      {"simulated_time", s.simulated_time},
      {"wall_seconds", s.wall_seconds},
      {"particle_steps_per_second", s.particle_steps_per_second},
      {"threads", s.threads},
      {"peak_rss_bytes", s.peak_rss_bytes},
      {"mass_drift", s.mass_drift},
      {"volume_drift", s.volume_drift},
      {"version", kVersion},
      {"git_revision", kGitRevision},
      {"build_type", kBuildType},
  };
  if (s.extra.is_null()) return j;
  if (!s.extra.is_object()) {
    throw std::invalid_argument("summary.json: extra must be a JSON object, got " +
                                std::string(s.extra.type_name()));
  }
  for (const auto& [key, value] : s.extra.items()) {
    if (j.contains(key)) {
      throw std::invalid_argument("summary.json: extra key \"" + key +
                                  "\" collides with a standard key");
    }
    j[key] = value;
  }
  return j;
}

void write_summary_json(const std::filesystem::path& path, const RunSummary& summary) {
  // Replace, not throw, on invalid UTF-8 in a case name: the summary of a finished run matters
  // more than one mangled character.
  write_file_atomically(
      path,
      summary_json(summary).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace meniscus
