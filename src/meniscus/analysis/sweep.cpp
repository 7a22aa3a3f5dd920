#include "meniscus/analysis/sweep.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "meniscus/analysis/theory.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTheorySamples = 200;

template <typename T>
bool parse_whole(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && at == end;
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

double fit_value(const SweepRow& r, double DampedFit::*field) {
  return r.analysis && r.analysis->fit ? (*r.analysis->fit).*field : kNaN;
}

double analysis_value(const SweepRow& r, double RunAnalysis::*field) {
  return r.analysis ? (*r.analysis).*field : kNaN;
}

std::string status_of(const SweepRow& r) { return r.completed ? "complete" : "failed"; }

// The numbers of a row, in the column order of sweep_csv after value, status and exit code.
std::vector<double> row_numbers(const SweepRow& r) {
  return {fit_value(r, &DampedFit::omega),
          fit_value(r, &DampedFit::omega_sigma),
          analysis_value(r, &RunAnalysis::omega_theory),
          r.analysis ? r.analysis->rel_error() : kNaN,
          fit_value(r, &DampedFit::gamma),
          analysis_value(r, &RunAnalysis::damping_rate_theory),
          analysis_value(r, &RunAnalysis::max_aspect_ratio),
          analysis_value(r, &RunAnalysis::mass_drift),
          analysis_value(r, &RunAnalysis::volume_drift),
          r.wall_seconds};
}

std::string csv_quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char ch : s)
    q += ch == '"' ? std::string("\"\"") : std::string(1, ch == '\n' ? ' ' : ch);
  return q + "\"";
}

std::string markdown_cell(const std::string& s) {
  std::string cell;
  for (const char ch : s)
    cell += ch == '|' ? std::string("\\|") : std::string(1, ch == '\n' ? ' ' : ch);
  return cell;
}

}  // namespace

SweepRange parse_sweep_range(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument(fmt::format("`{}`: expected KEY=LO:HI:N", text));
  SweepRange r;
  r.key = trimmed(text.substr(0, eq));
  if (r.key.empty()) throw std::invalid_argument(fmt::format("`{}`: no key before '='", text));
  std::vector<std::string> parts;
  for (std::size_t start = eq + 1;;) {
    const auto colon = text.find(':', start);
    parts.push_back(trimmed(
        text.substr(start, colon == std::string::npos ? std::string::npos : colon - start)));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3) {
    throw std::invalid_argument(
        fmt::format("`{}`: expected KEY=LO:HI:N, got {} field(s) after '='", text, parts.size()));
  }
  if (!parse_whole(parts[0], r.lo) || !std::isfinite(r.lo)) {
    throw std::invalid_argument(fmt::format("`{}`: LO `{}` is not a number", text, parts[0]));
  }
  if (!parse_whole(parts[1], r.hi) || !std::isfinite(r.hi)) {
    throw std::invalid_argument(fmt::format("`{}`: HI `{}` is not a number", text, parts[1]));
  }
  if (!parse_whole(parts[2], r.count) || r.count < 1 || r.count > 10000) {
    throw std::invalid_argument(
        fmt::format("`{}`: N `{}` is not an integer in 1..10000", text, parts[2]));
  }
  return r;
}

std::vector<double> sweep_values(const SweepRange& range) {
  std::vector<double> v;
  for (int i = 0; i < range.count; ++i) {
    // The last value is hi itself, not lo + (count - 1) * step with its rounding.
    double x = i + 1 == range.count && range.count > 1
                   ? range.hi
                   : range.lo + i * (range.hi - range.lo) / std::max(1, range.count - 1);
    // A value within a few units in the last place of a 15-digit decimal is that decimal, so
    // that 0.1:0.5:5 gives 0.3, not 0.30000000000000004 (in the run's --set, its folder's name
    // and the table); any other value (0.5 + 4.5 / 7) is left as it is.
    const std::string digits = fmt::format("{:.15g}", x);
    double rounded = x;
    std::from_chars(digits.data(), digits.data() + digits.size(), rounded);
    if (std::abs(rounded - x) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(x)) {
      x = rounded;
    }
    v.push_back(x);
  }
  return v;
}

std::string sweep_value_text(double value) { return fmt::format("{}", value); }

std::string sweep_run_folder(std::size_t index, std::size_t count, double value) {
  const int width =
      std::max<int>(2, static_cast<int>(fmt::format("{}", count > 0 ? count - 1 : 0).size()));
  return fmt::format("run_{:0{}d}_{}", index, width, sweep_value_text(value));
}

SweepRow collect_sweep_row(double value, int exit_code, const fs::path& run_dir,
                           const AnalysisOptions& options) {
  SweepRow row;
  row.value = value;
  row.exit_code = exit_code;
  row.completed = exit_code == 0;
  try {
    row.analysis = analyze_run(run_dir, options);
    if (!row.analysis->fit) row.note = row.analysis->fit_error;
  } catch (const std::exception& e) {
    row.note = e.what();
  }
  std::ifstream in(run_dir / "summary.json");
  if (in) {
    const auto summary = nlohmann::json::parse(in, nullptr, false);
    if (summary.is_object() && summary.contains("wall_seconds") &&
        summary["wall_seconds"].is_number()) {
      row.wall_seconds = summary["wall_seconds"].get<double>();
    }
  }
  return row;
}

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::string out =
      "value,status,exit_code,omega,omega_uncertainty,omega_theory,rel_error,damping_rate,damping_"
      "rate_theory,"
      "max_aspect_ratio,mass_drift,volume_drift,wall_seconds,note\n";
  for (const SweepRow& r : rows) {
    out += fmt::format("{},{},{}", sweep_value_text(r.value), status_of(r), r.exit_code);
    for (const double v : row_numbers(r))
      out += std::isfinite(v) ? fmt::format(",{:.10g}", v) : ",";
    out += fmt::format(",{}\n", csv_quoted(r.note));
  }
  return out;
}

std::string sweep_markdown(const std::string& key, const std::vector<SweepRow>& rows) {
  std::string out = fmt::format(
      "| {} | status | omega (rad/s) | +- | theory (rad/s) | rel. error | damping (1/s) | theory "
      "(1/s) | "
      "max aspect | mass drift | volume drift | wall (s) | note |\n",
      key);
  out += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const SweepRow& r : rows) {
    out += fmt::format("| {} | {}", sweep_value_text(r.value),
                       r.completed ? "complete" : fmt::format("failed (exit {})", r.exit_code));
    for (const double v : row_numbers(r))
      out += std::isfinite(v) ? fmt::format(" | {:.5g}", v) : " | -";
    out += fmt::format(" | {} |\n", markdown_cell(r.note));
  }
  return out;
}

PlotSpec sweep_plot(const std::string& key, const std::vector<SweepRow>& rows) {
  PlotSpec spec;
  spec.title = fmt::format("Oscillation frequency against {}", key);
  spec.x_label = key;
  spec.y_label = "omega (rad/s)";
  spec.legend = PlotSpec::kBottomRight;
  PlotSeries measured, theory;
  measured.label = "measured (damped-cosine fit)";
  measured.style = PlotSeries::kMarkers;
  measured.colour = 0;
  measured.marker = 0;
  theory.style = PlotSeries::kLine;
  theory.colour = 6;  // black
  const RunAnalysis* reference = nullptr;
  for (const SweepRow& r : rows) {
    if (r.analysis && reference == nullptr) reference = &*r.analysis;
    if (!r.analysis) continue;
    measured.x.push_back(r.value);
    measured.y.push_back(r.analysis->omega());
    theory.x.push_back(r.value);
    theory.y.push_back(r.analysis->omega_theory);
  }
  if (reference != nullptr) {
    theory.label =
        fmt::format("theory, {}D mode {}, each run's R", reference->dimension, reference->mode);
    if (key == "fluid.surface_tension" && rows.size() > 1 && reference->radius > 0.0 &&
        reference->density > 0.0) {
      theory.label = fmt::format("theory, {}D mode {}, R = {:.4g} mm", reference->dimension,
                                 reference->mode, 1e3 * reference->radius);
      theory.x.clear();
      theory.y.clear();
      const double lo = rows.front().value, hi = rows.back().value;
      for (int k = 0; k < kTheorySamples; ++k) {
        const double sigma = lo + (hi - lo) * k / (kTheorySamples - 1);
        theory.x.push_back(sigma);
        theory.y.push_back(sigma >= 0.0
                               ? rayleigh_frequency(reference->dimension, reference->mode, sigma,
                                                    reference->density, reference->radius)
                               : kNaN);
      }
    } else {
      theory.style = PlotSeries::kLineMarkers;
      theory.marker = 1;
      theory.hollow = true;
    }
  }
  spec.series = {theory, measured};
  return spec;
}

std::vector<fs::path> write_sweep_report(const fs::path& dir, const std::string& key,
                                         const std::vector<SweepRow>& rows) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"sweep.csv", sweep_csv(rows)},
      {"sweep.md", sweep_markdown(key, rows)},
      {"sweep.png", plot_png_document(sweep_plot(key, rows))},
  };
  std::vector<fs::path> written;
  for (const auto& [name, bytes] : files) {
    write_file_atomically(dir / name, bytes);
    written.push_back(dir / name);
  }
  return written;
}

}  // namespace meniscus
