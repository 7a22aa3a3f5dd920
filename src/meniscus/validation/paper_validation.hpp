#pragma once
// The dynamics validation report (`meniscus validate-paper`, docs/validation/dynamics.md):
// section 3 of Zhang (2010) reproduced from the case files in cases/.
//
//   plan_paper_validation  which runs: case file, --set overrides, end time (from the Rayleigh
//                          period for the oscillating drops), estimated cost;
//   reusable_run           whether a run folder already holds a complete run of exactly that
//                          case (then it is not run again; in quick mode a complete run of a
//                          shortened case to its full end time is taken instead, full_length);
//   resumable_run          whether it holds an interrupted run of that case with a checkpoint
//                          (then it is continued from there, not started again);
//   collect_paper_run      the numbers of one finished (or failed) run folder: the frequency fit
//                          and theory (analysis/run_analysis.hpp), shape, energy and speeds from
//                          diagnostics.csv, particles flying off from the last frames/*.csv,
//                          the snapshots picked for the strips;
//   write_paper_validation dynamics.md, dynamics.json and the figures under dynamics/.
// Starting the runs (child processes) is the command line's job (app/command_validate_paper.cpp).
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "meniscus/analysis/run_analysis.hpp"
#include "meniscus/validation/flying_particles.hpp"
#include "meniscus/validation/outline_roundness.hpp"

namespace meniscus {

// The groups of runs, in report order: frequency_2d_798, frequency_2d_3224, frequency_2d_12878,
// frequency_3d, resolution_2d, viscous_drops, square_2d, cube_3d, collisions_2d, collisions_3d.
const std::vector<std::string>& paper_validation_groups();

// resolution_2d: the 2D drop case files as shipped (sigma 2.5, water's viscosity) at R/dx = 16
// and 32; the report adds frequency_2d_12878's run for R/dx = 64. The error against the exact
// viscous drop and its observed order between resolutions, and the damping beyond the viscous
// theory as an equivalent viscosity.
struct ResolutionRun {
  const char* name;
  const char* case_file;
};
const std::vector<ResolutionRun>& resolution_runs();

// viscous_drops: the drop cases with the viscosity that gives an Ohnesorge number
// Oh = mu / sqrt(rho sigma R) of 0.01 and 0.1, in 2D at R/dx = 32 and in 3D at R/dx = 13.7
// (quick mode: 2D only); frequency and damping against the exact linear theory.
struct ViscousRun {
  const char* name;
  const char* case_file;
  double ohnesorge;
};
const std::vector<ViscousRun>& viscous_runs();
// The targets of the one method (docs/method.md): damping |fit / exact - 1| at Oh 0.01 to 0.1,
// and the frequency |omega / exact - 1| of every drop.
inline constexpr double kViscousDampingTolerance = 0.15;
inline constexpr double kOneMethodFrequencyTolerance = 0.01;
// The energy budget: no run's total energy may rise by more than this share of its initial
// kinetic plus surface energy.
inline constexpr double kEnergyRiseTolerance = 0.01;

// Throughputs behind the time estimates: particle-steps per second on one core of the machine
// the report was developed on (2-core AMD EPYC, Debian 12, GCC 12 Release), with surface
// tension on, two runs at a time, measured over a full report with detection once per step:
// 8.9e5 over the 2D runs, 9.7e4 over the 3D ones (7.1e4-7.6e4 for the collisions, 9.7e4 the
// cube, 1.2e5 the drops), rounded down.
inline constexpr double kParticleStepsPerSecond2d = 8.5e5;
inline constexpr double kParticleStepsPerSecond3d = 9.5e4;

enum class PaperRunKind { kFrequency, kRelaxation, kCollision };

struct PaperRunSpec {
  std::string group;  // one of paper_validation_groups()
  std::string name;   // the run's folder under the runs folder, e.g. "frequency_2d_798/sigma_0.5"
  PaperRunKind kind = PaperRunKind::kFrequency;
  std::filesystem::path case_file;
  std::vector<std::string> overrides;  // KEY=VALUE, as given to `meniscus run --set`
  int dimension = 2;
  double surface_tension = 0.0;  // N/m, as run
  double density = 0.0;          // kg/m^3
  double spacing = 0.0;          // dx, m
  double end_time = 0.0;         // s, as run
  double case_end_time = 0.0;    // s, the case file's own
  double output_every = 0.0;     // s, as run
  bool shortened = false;        // quick mode cut the end time below the case's
  // Frequency runs: R from the case's semi-axes (2D sqrt(a b), 3D cbrt(a b c)) and the mode-2
  // Rayleigh period 2 pi / omega at that R, which sets end_time.
  double radius = std::numeric_limits<double>::quiet_NaN();
  double rayleigh_period = std::numeric_limits<double>::quiet_NaN();
  // The cost: particles estimated from the bodies' volume / dx^dim, steps from the time step.
  double estimated_particles = 0.0;
  double time_step = 0.0;
  // Steps of the relaxation before the run (relaxation_steps of relax.hpp; it may stop early at
  // its tolerance). Counted on every particle of the case.
  double relaxation_steps = 0.0;
  double estimated_steps() const;    // of the run, without the relaxation
  double particle_steps() const;     // run and relaxation
  double estimated_seconds() const;  // on one core, at the rates above
};

struct PaperPlanOptions {
  std::filesystem::path cases_dir = "cases";
  bool quick = false;
  // Group names (paper_validation_groups()); empty: every group (frequency_2d_12878 only in
  // full mode). A group named here runs even in quick mode.
  std::vector<std::string> only;
  // Rules of the frequency runs.
  double periods_2d = 2.2, periods_3d = 1.5;
  double quick_3d_end_fraction = 1.0 / 3.0;  // quick mode: 3D square/cube/collision end times
};

// The groups the options select, in report order. std::invalid_argument naming an unknown
// group.
std::vector<std::string> selected_paper_groups(const PaperPlanOptions& options);

// The runs, in report order. Reads every case file the selected groups need (IoError naming the
// file and --cases when one is missing; CaseError when one is invalid); nothing is written.
std::vector<PaperRunSpec> plan_paper_validation(const PaperPlanOptions& options);

// The plan as text, one line per run and a total, with the wall-time estimate for `jobs` runs at
// a time (longest first).
std::string paper_plan_text(const std::vector<PaperRunSpec>& plan, int jobs);
// That estimate: the makespan of running the plan longest first, `jobs` at a time, s.
double estimated_wall_seconds(const std::vector<PaperRunSpec>& plan, int jobs);

// The folder of a run under the runs folder.
std::filesystem::path paper_run_dir(const std::filesystem::path& runs_dir,
                                    const PaperRunSpec& spec);

// True when `run_dir` has a summary.json with "status": "complete" and a case.toml that reads
// back to the same resolved case as the spec's case file with its overrides (the source name
// aside). `why` (when given) says what did not match.
bool reusable_run(const PaperRunSpec& spec, const std::filesystem::path& run_dir,
                  std::string* why = nullptr);

// The checkpoint to continue `run_dir` from when it holds an interrupted run of the spec's case:
// no summary.json (the run was killed) or one saying "status": "interrupted", a case.toml of
// the same resolved case, and a checkpoint that verifies. `meniscus run --resume` continues it
// bitwise as if it had never stopped. Otherwise nothing, and `why` (when given) says why not.
std::optional<std::filesystem::path> resumable_run(const PaperRunSpec& spec,
                                                   const std::filesystem::path& run_dir,
                                                   std::string* why = nullptr);

// A run quick mode shortened, to its case file's own end time again (the time.end override
// dropped): a complete run of that is reused in its place rather than cut short and redone.
PaperRunSpec full_length(PaperRunSpec spec);

// ---------------------------------------------------------------------------------------------
// The numbers of a run.

// A value read at a time: the diagnostics row nearest it.
struct TimedValue {
  double time = 0.0;                                           // asked
  double row_time = std::numeric_limits<double>::quiet_NaN();  // of the row used
  double value = std::numeric_limits<double>::quiet_NaN();
  double paper = std::numeric_limits<double>::quiet_NaN();  // the paper's value there
  bool reached = false;  // the record reaches the time (within one step)
};

struct KineticEnergy {
  double start = 0.0, max = 0.0, max_time = 0.0, end = 0.0;  // J (per unit depth in 2D)
  // Peak over the last third of the record / peak over the first third: below 1 when the
  // oscillation decays.
  double envelope_ratio = std::numeric_limits<double>::quiet_NaN();
  double early_peak_time = std::numeric_limits<double>::quiet_NaN();  // s, of those two peaks
  double late_peak_time = std::numeric_limits<double>::quiet_NaN();
  bool decaying() const { return envelope_ratio < 1.0; }
};

// What the liquid's own viscosity lets a relaxing square or cube lose between those two peaks.
// Their symmetry excites mode 4 and higher, never 2; mode 4 decays slowest, at Lamb's rate
// gamma_4 (theory.hpp), so the kinetic energy's peaks, squares of the amplitude, fall at most
// as exp(-2 gamma_4 dt). The viscosity that would make mode 4 decay as the run's peaks do is
// the run's equivalent viscosity (an upper estimate: energy in the faster modes 6, 8, ... decays
// sooner).
struct RelaxationDecay {
  double radius = std::numeric_limits<double>::quiet_NaN();  // m, of the circle / sphere
  double mode4_rate = std::numeric_limits<double>::quiet_NaN();  // gamma_4, 1/s
  double theory_envelope_ratio = std::numeric_limits<double>::quiet_NaN();
  double equivalent_viscosity = std::numeric_limits<double>::quiet_NaN();  // Pa s
  double viscosity = std::numeric_limits<double>::quiet_NaN();  // Pa s, the liquid's
};

// A snapshot chosen for a strip.
struct StripFrame {
  double time = 0.0;        // asked
  double frame_time = 0.0;  // of the picture used: k * output.every (the last at the end)
  std::filesystem::path png;
  std::string label;  // the paper's shape there, or empty
};

struct PaperRunResult {
  PaperRunSpec spec;
  std::filesystem::path dir;
  // What happened.
  bool completed = false;  // exit code 0 and summary.json "status": "complete"
  bool reused = false;
  long resumed_from_step = -1;  // summary.json's, when its last part was resumed
  int exit_code = 0;
  std::string error;  // a failed run's: summary.json "error", else the last line of log.txt
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();  // summary.json
  double simulated_time = std::numeric_limits<double>::quiet_NaN();
  std::size_t particles = 0;
  long steps = 0;
  std::string git_revision;  // of the program that made the run
  // analyze_run on the folder (also for a failed run's partial record); analysis_error says why
  // there is none.
  std::optional<RunAnalysis> analysis;
  std::string analysis_error;
  // From diagnostics.csv (NaN / empty when it could not be read).
  double final_aspect_ratio = std::numeric_limits<double>::quiet_NaN();  // last row
  double final_time = std::numeric_limits<double>::quiet_NaN();
  KineticEnergy kinetic;
  std::vector<TimedValue> speeds;   // max_speed at the paper's times
  // sqrt(2 KE / M) at the same times: whether the largest speed is the flow's or a few particles'.
  std::vector<TimedValue> rms_speeds;
  RelaxationDecay decay;  // relaxation runs
  std::vector<TimedValue> aspects;  // aspect ratio at the paper's times (2D head-on: 0.057 s)
  std::vector<double> aspect_time, aspect_ratio;  // the history, thinned to <= 2000 points
  // Collisions: the extent across the approach over the extent along it (approach = the axis
  // of body[0]'s largest velocity component, across = x, or y when the approach is along x).
  // Below 1 while the drops approach; its maximum is the coalesced drop's stretch, which is
  // what the paper's largest aspect ratio measures (max / min extent also counts the pair of
  // drops side by side before they merge).
  double max_elongation = std::numeric_limits<double>::quiet_NaN();
  double max_elongation_time = std::numeric_limits<double>::quiet_NaN();
  std::string diagnostics_error;
  // Relaxation and collision runs: the last particle frame.
  std::optional<FlyingParticles> flying;
  std::filesystem::path flying_frame;
  std::string flying_error;
  // Relaxation runs: how round the outline of the first and the last particle frame is
  // (outline_roundness.hpp); outline_error says why one is missing.
  std::optional<OutlineRoundness> outline_start, outline_end;
  std::string outline_error;
  // The outline aspect ratio of every particle frame that has one (time = frame number times
  // output.every), and its largest over the last quarter of the run.
  std::vector<double> outline_time, outline_aspect;
  double outline_late_max = std::numeric_limits<double>::quiet_NaN();
  // Snapshots for the strip (relaxation and collision runs), and what was missing.
  std::vector<StripFrame> strip;
  std::string strip_note;
  std::filesystem::path strip_png;  // set by write_paper_validation, relative to the report

  bool failed() const { return !completed; }
};

// The result of one run from its folder; `exit_code` and `reused` from the scheduler. Never
// throws for a bad or missing file: each problem becomes the corresponding *_error.
PaperRunResult collect_paper_run(const PaperRunSpec& spec, const std::filesystem::path& run_dir,
                                 int exit_code, bool reused);

// ---------------------------------------------------------------------------------------------
// The report.

struct PaperValidation {
  PaperPlanOptions options;
  std::vector<std::string> groups;   // selected, in report order
  std::vector<PaperRunResult> runs;  // in plan order
  std::filesystem::path runs_dir;
  std::string command;  // the command line that made it
  std::string date;     // UTC, ISO 8601
  int jobs = 1;
  double total_seconds = 0.0;
};

// One resolution of the oscillating drop, summarised against its target.
struct FrequencySummary {
  std::string group;
  std::string label;    // "2D, R/dx = 16 (paper: 798 particles)"
  double target = 0.0;  // max |relative error|: the paper's, or our goal for 12878
  bool target_is_paper = true;
  std::size_t runs = 0, fitted = 0;  // completed runs with a frequency
  double max_abs_error = std::numeric_limits<double>::quiet_NaN();
  bool met = false;  // every run fitted and max_abs_error <= target
  // The same against the inviscid drop of the same start (analysis/inviscid_drop.hpp): the
  // discretisation's error without the amplitude's own shift. Not a target; NaN without one.
  double max_abs_error_inviscid = std::numeric_limits<double>::quiet_NaN();
};
std::vector<FrequencySummary> frequency_summaries(const PaperValidation& v);
// log2(e_798 / e_3224) of the max errors (NaN unless both exist).
double frequency_convergence_order(const PaperValidation& v);

std::string paper_markdown(const PaperValidation& v);
std::string paper_json(const PaperValidation& v);
// A few lines for the terminal: each target with its number and PASS / NOT MET.
std::string paper_summary_text(const PaperValidation& v);

// Creates `dir` and dir/dynamics and writes dynamics.md, dynamics.json and the figures
// (frequency_2d.png, frequency_3d.png, frequency_error.png, collision_aspect_ratio.png,
// strip_<run>.png; only those with data), each atomically. A strip that cannot be composed is
// noted in the report instead. Returns the paths written.
std::vector<std::filesystem::path> write_paper_validation(const std::filesystem::path& dir,
                                                          PaperValidation& v);

}  // namespace meniscus
