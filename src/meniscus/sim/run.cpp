#include "meniscus/sim/run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/csv_frame_writer.hpp"
#include "meniscus/io/png_writer.hpp"
#include "meniscus/io/process_stats.hpp"
#include "meniscus/io/pvd_writer.hpp"
#include "meniscus/io/summary_json.hpp"
#include "meniscus/io/vtu_writer.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/relax.hpp"
#include "meniscus/sim/simulation.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Removes what an earlier run left in the folder (our files only), so that frames of two runs
// never mix.
void clear_previous_outputs(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  for (const char* sub : {"frames", "snapshots"}) fs::remove_all(dir / sub, ec);
  for (const std::string& file : {std::string("diagnostics.csv"), std::string("summary.json"),
                                 std::string("case.toml"), name + ".pvd"}) {
    fs::remove(dir / file, ec);
  }
}

void make_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, ec.message(), "create");
}

class Progress {
 public:
  Progress(ProgressMode mode, double end_time) : end_(end_time), start_(Clock::now()) {
    if (mode == ProgressMode::kAuto) mode = isatty(STDERR_FILENO) ? ProgressMode::kTerminal : ProgressMode::kLog;
    mode_ = mode;
  }

  void update(double time, long steps, bool force = false) {
    if (mode_ == ProgressMode::kQuiet) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const double interval = mode_ == ProgressMode::kTerminal ? 0.25 : 10.0;
    if (!force && since < interval) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = wall > 0 ? static_cast<double>(steps) / wall : 0.0;
    const double eta = time > 0 ? wall * (end_ - time) / time : 0.0;
    const std::string line = fmt::format("t = {:.4e} / {:.4e} s ({:5.1f} %)  step {}  {:.0f} steps/s  ETA {:.0f} s",
                                         time, end_, 100.0 * time / end_, steps, rate, eta);
    if (mode_ == ProgressMode::kTerminal) {
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  void finish() {
    if (mode_ == ProgressMode::kTerminal) std::fprintf(stderr, "\n");
  }

 private:
  ProgressMode mode_;
  double end_;
  Clock::time_point start_;
  Clock::time_point last_{};
};

void log_fill(const Case& c, const FillReport& fill, const RelaxReport& relax) {
  for (std::size_t b = 0; b < fill.bodies.size(); ++b) {
    const BodyFillReport& r = fill.bodies[b];
    std::fprintf(stderr,
                 "body[%zu]: %s fill, %zu particles (%s, %d sweeps, last shift %.1e dx), packing "
                 "density error %+.2e..%+.2e, masses %.4f..%.4f rho0 dx^dim, density error left "
                 "%.1e\n",
                 b, c.bodies[b].fill.c_str(), r.particles, r.layout.c_str(), r.packing_sweeps,
                 r.packing_last_shift / c.discretization.spacing, r.packing_error_min,
                 r.packing_error_max, r.min_mass, r.max_mass, r.max_density_error);
  }
  if (relax.ran) {
    std::fprintf(stderr,
                 "relaxation: %ld damped steps (%.3g s), largest speed %.2e -> %.2e m/s, density "
                 "%.6g..%.6g kg/m^3\n",
                 relax.steps, relax.simulated_time, relax.initial_max_speed, relax.final_max_speed,
                 relax.min_density, relax.max_density);
  }
}

nlohmann::json fill_json(const Case& c, const FillReport& fill) {
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t b = 0; b < fill.bodies.size(); ++b) {
    const BodyFillReport& r = fill.bodies[b];
    bodies.push_back({{"fill", c.bodies[b].fill},
                      {"layout", r.layout},
                      {"particles", r.particles},
                      {"target_density", r.target_density},
                      {"packing_sweeps", r.packing_sweeps},
                      {"packing_last_shift", r.packing_last_shift},
                      {"packing_density_error_min", r.packing_error_min},
                      {"packing_density_error_max", r.packing_error_max},
                      {"min_mass_ratio", r.min_mass},
                      {"max_mass_ratio", r.max_mass},
                      {"density_error_after_masses", r.max_density_error},
                      {"mass_iterations", r.mass_iterations}});
  }
  return bodies;
}

template <int Dim>
RunResult run(const Case& c, const RunOptions& options) {
  const auto wall_start = Clock::now();
  FillReport fill;
  ParticleStore<Dim> initial = fill_bodies<Dim>(c, &fill);
  const RelaxReport relax = relax_bodies<Dim>(c, initial);
  if (options.progress != ProgressMode::kQuiet) log_fill(c, fill, relax);
  const fs::path& dir = options.out_dir;
  make_directory(dir);
  clear_previous_outputs(dir, c.name);
  const bool want_vtu = c.wants("vtu"), want_csv = c.wants("csv"), want_png = c.wants("png");
  if (want_vtu || want_csv) make_directory(dir / "frames");
  if (want_png) make_directory(dir / "snapshots");
  write_file_atomically(dir / "case.toml", resolved_case_toml(c));

  Simulation<Dim> sim(c, std::move(initial));
  AppendFile diagnostics_file(dir / "diagnostics.csv");
  diagnostics_file.append(diagnostics_csv_header<Dim>() + "\n");
  PvdSeries pvd(dir / (c.name + ".pvd"));
  // A view fixed by the initial shape (with room for it to stretch), so frames line up.
  PngStyle style = png_style_for(sim.particles(), c.discretization.spacing, 0.35);
  style.title = c.name;

  const auto first = sim.diagnostics();
  long frame = 0;
  auto write_frame = [&]() {
    const std::string number = fmt::format("{:06d}", frame);
    const FrameInfo info{sim.time(), sim.steps(), c.name};
    if (want_vtu) {
      write_vtu(dir / "frames" / (number + ".vtu"), sim.particles(), info);
      pvd.add(sim.time(), "frames/" + number + ".vtu");
      pvd.write();
    }
    if (want_csv) write_csv_frame(dir / "frames" / (number + ".csv"), sim.particles());
    if (want_png) {
      PngStyle s = style;
      s.time = sim.time();
      s.speed_max = std::max(sim.diagnostics().max_speed, 1e-6);
      write_png(dir / "snapshots" / (number + ".png"), sim.particles(), s);
    }
    ++frame;
  };
  auto write_diagnostics = [&]() { diagnostics_file.append(diagnostics_csv_row<Dim>(sim.diagnostics())); };

  RunResult result;
  result.particles = sim.particles().owned;
  Progress progress(options.progress, c.time.end);
  write_diagnostics();
  write_frame();
  double next_frame = c.output.every;
  const double end = c.time.end;
  try {
    while (sim.time() < end * (1.0 - 1e-12) && (c.time.max_steps == 0 || sim.steps() < c.time.max_steps)) {
      sim.step(std::min(next_frame, end));
      const bool frame_due = sim.time() >= next_frame * (1.0 - 1e-12);
      const bool last = sim.time() >= end * (1.0 - 1e-12);
      if (sim.steps() % c.output.diagnostics_every == 0 || last) write_diagnostics();
      if (frame_due || last) {
        write_frame();
        while (next_frame <= sim.time() * (1.0 + 1e-12)) next_frame += c.output.every;
      }
      progress.update(sim.time(), sim.steps());
    }
    result.completed = true;
  } catch (const NumericalError& e) {
    result.error = e.what();
  }
  progress.update(sim.time(), sim.steps(), true);
  progress.finish();
  diagnostics_file.flush();

  const auto last = sim.diagnostics();
  result.steps = sim.steps();
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  RunSummary summary;
  summary.case_name = c.name;
  summary.source = c.source;
  summary.dimension = Dim;
  summary.particles = result.particles;
  summary.steps = result.steps;
  summary.simulated_time = sim.time();
  summary.wall_seconds = result.wall_seconds;
  summary.particle_steps_per_second =
      result.wall_seconds > 0 ? static_cast<double>(result.particles) * result.steps / result.wall_seconds : 0.0;
  summary.threads = omp_get_max_threads();
  summary.peak_rss_bytes = peak_rss_bytes();
  summary.mass_drift = (last.mass - first.mass) / first.mass;
  summary.volume_drift = (last.volume - first.volume) / first.volume;
  summary.extra["status"] = result.completed ? "complete" : "failed";
  if (!result.completed) summary.extra["error"] = result.error;
  summary.extra["dt"] = sim.dt();
  summary.extra["dt_limit"] = sim.limits().binding();
  summary.extra["frames"] = frame;
  summary.extra["engine_bytes_per_particle"] =
      static_cast<double>(sim.bytes()) / static_cast<double>(result.particles);
  summary.extra["momentum_drift"] = (last.momentum - first.momentum).norm();
  summary.extra["initial_state"] = fill_json(c, fill);
  const StageSeconds& st = sim.stage_seconds();
  summary.extra["stage_seconds"] = {{"neighbours", st.neighbours},
                                    {"detection", st.detection},
                                    {"density", st.density},
                                    {"reconstruction", st.reconstruction},
                                    {"forces", st.forces},
                                    {"integration", st.integration}};
  summary.extra["relaxation"] = {{"ran", relax.ran},
                                 {"steps", relax.steps},
                                 {"simulated_time", relax.simulated_time},
                                 {"initial_max_speed", relax.initial_max_speed},
                                 {"final_max_speed", relax.final_max_speed},
                                 {"min_density", relax.min_density},
                                 {"max_density", relax.max_density}};
  write_summary_json(dir / "summary.json", summary);
  return result;
}

}  // namespace

RunResult run_case(const Case& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  return c.dimension == 2 ? run<2>(c, options) : run<3>(c, options);
}

}  // namespace meniscus
