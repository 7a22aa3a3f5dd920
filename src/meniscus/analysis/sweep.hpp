#pragma once
// A parameter sweep (meniscus sweep): the swept values, and the report of the finished runs,
// DIR/sweep.csv, DIR/sweep.md and DIR/sweep.png (omega against the swept value, with theory).
// Starting the runs is the command line's job (app/command_sweep.cpp).
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "meniscus/analysis/run_analysis.hpp"
#include "meniscus/io/plot.hpp"

namespace meniscus {

struct SweepRange {
  std::string key;  // a case key, as for --set
  double lo = 0.0, hi = 0.0;
  int count = 0;  // >= 1
};

// "KEY=LO:HI:N"; std::invalid_argument saying what is wrong (no '=', not three fields, a bound
// that is not a finite number, N not an integer >= 1).
SweepRange parse_sweep_range(const std::string& text);

// `count` values evenly spaced from lo to hi, both included (count 1: lo alone).
std::vector<double> sweep_values(const SweepRange& range);

// A value as given to --set: the shortest text that reads back to the same double.
std::string sweep_value_text(double value);

// The run's folder under the sweep's: run_XX_<value>, XX the index with at least two digits.
std::string sweep_run_folder(std::size_t index, std::size_t count, double value);

struct SweepRow {
  double value = 0.0;
  bool completed = false;
  int exit_code = 0;  // of the run; 128 + the signal for a run killed by one
  std::optional<RunAnalysis> analysis;
  std::string note;  // why there is no analysis or no frequency
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();  // from summary.json
};

// A finished run's row: analyze_run on its folder (failures become the note) and the wall
// time from its summary.json when there is one.
SweepRow collect_sweep_row(double value, int exit_code, const std::filesystem::path& run_dir,
                           const AnalysisOptions& options);

// Columns: value,status,exit_code,omega,omega_uncertainty,omega_theory,rel_error,damping_rate,
// damping_rate_theory,max_aspect_ratio,mass_drift,volume_drift,wall_seconds,note; missing
// values empty.
std::string sweep_csv(const std::vector<SweepRow>& rows);
std::string sweep_markdown(const std::string& key, const std::vector<SweepRow>& rows);
// Measured omega as markers; theory as a finely sampled line when the key is
// fluid.surface_tension (omega ~ sqrt(sigma) at the first analysed run's radius), else at the
// swept points.
PlotSpec sweep_plot(const std::string& key, const std::vector<SweepRow>& rows);

// sweep.csv, sweep.md and sweep.png in `dir`, each written atomically; returns their paths.
std::vector<std::filesystem::path> write_sweep_report(const std::filesystem::path& dir,
                                                      const std::string& key,
                                                      const std::vector<SweepRow>& rows);

}  // namespace meniscus
