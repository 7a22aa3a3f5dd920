// meniscus sweep CASE.toml --set-range KEY=LO:HI:N [--set KEY=VALUE ...] [--out DIR] [--jobs J]
//                [--threads-per-run T] [--from T0]
// Runs the case once per value of KEY, each as a child `meniscus run` in DIR/run_XX_<value>
// (its output in log.txt there), at most J at a time; then analyzes every run and writes
// DIR/sweep.csv, sweep.md and sweep.png (analysis/sweep.hpp). Exit 1 when any run failed.
#include <fmt/format.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/analysis/sweep.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string case_file;
  std::string range;
  std::vector<std::string> overrides;
  std::string out;  // empty: results/sweep_<case name>
  int jobs = 0;     // 0: cores / threads per run
  int threads = 1;
  double from = -std::numeric_limits<double>::infinity();
};

struct Run {
  double value;
  std::vector<std::string> overrides;
  fs::path dir;
  int exit_code = -1;
};

// Every run's overrides read through the case reader, so that a bad key or value is refused
// (CaseError, exit 3) before any folder is made or run started. Returns the case name.
std::string validate(const Options& o, const SweepRange& range, std::vector<Run>& runs) {
  std::string name;
  for (const double value : sweep_values(range)) {
    Run run{value, o.overrides, {}};
    run.overrides.push_back(range.key + "=" + sweep_value_text(value));  // last, so it wins
    name = read_case_file(o.case_file, run.overrides).name;
    runs.push_back(std::move(run));
  }
  return name;
}

// Runs them all, `jobs` at a time, and records their exit codes.
void run_all(const Options& o, const SweepRange& range, std::vector<Run>& runs, int jobs) {
  run_children(
      runs.size(), jobs,
      [&](std::size_t i) {
        const Run& run = runs[i];
        std::vector<std::string> args = {"run", o.case_file};
        for (const auto& s : run.overrides) args.insert(args.end(), {"--set", s});
        args.insert(args.end(),
                    {"--out", run.dir.string(), "--threads", std::to_string(o.threads), "--quiet"});
        return ChildJob{std::move(args), run.dir / "log.txt"};
      },
      {},
      [&](std::size_t i, int exit_code, double seconds, std::size_t done) {
        Run& run = runs[i];
        run.exit_code = exit_code;
        const std::string outcome = exit_code == 0
                                        ? "complete"
                                        : fmt::format("failed (exit {}), see {}", exit_code,
                                                      (run.dir / "log.txt").string());
        std::printf("%s", fmt::format("[{}/{}] {} = {}: {} in {:.1f} s\n", done, runs.size(),
                                      range.key, sweep_value_text(run.value), outcome, seconds)
                              .c_str());
        std::fflush(stdout);
      });
}

}  // namespace

void register_sweep(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sweep",
                                     "Run a case for a range of values of one key, in parallel, "
                                     "and tabulate frequency against theory");
  sub->add_option("case", o->case_file, "Case file (TOML)")->required();
  sub->add_option("--set-range", o->range,
                  "The swept key and its values, KEY=LO:HI:N (N evenly spaced, both ends)")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              parse_sweep_range(text);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "KEY=LO:HI:N"));
  sub->add_option("--set", o->overrides,
                  "Override a case key in every run, KEY=VALUE (repeatable)");
  sub->add_option("--out,-o", o->out, "Sweep folder (default: results/sweep_<case name>)");
  sub->add_option("--jobs,-j", o->jobs, "Runs at a time (default: cores / threads per run)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--threads-per-run", o->threads, "OpenMP threads of each run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--from", o->from, "Start of the fitted time window of every run, s");
  commands.entries.emplace_back(sub, [o]() {
    const SweepRange range = parse_sweep_range(o->range);
    std::vector<Run> runs;
    const std::string name = validate(*o, range, runs);
    const fs::path dir =
        o->out.empty() ? fs::path("results") / ("sweep_" + name) : fs::path(o->out);
    for (std::size_t i = 0; i < runs.size(); ++i)
      runs[i].dir = dir / sweep_run_folder(i, runs.size(), runs[i].value);
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = o->jobs > 0 ? o->jobs : std::max(1, cores / o->threads);
    std::printf(
        "%s",
        fmt::format("sweep: {} runs of {} = {} .. {} in {}, {} at a time, {} thread(s) each\n",
                    runs.size(), range.key, range.lo, range.hi, dir.string(), jobs, o->threads)
            .c_str());
    std::fflush(stdout);
    run_all(*o, range, runs, jobs);

    AnalysisOptions analysis;
    analysis.from = o->from;
    std::vector<SweepRow> rows;
    bool all_complete = true;
    for (const Run& run : runs) {
      rows.push_back(collect_sweep_row(run.value, run.exit_code, run.dir, analysis));
      all_complete = all_complete && run.exit_code == 0;
    }
    const auto written = write_sweep_report(dir, range.key, rows);
    std::printf("\n%s\n", sweep_markdown(range.key, rows).c_str());
    for (const auto& path : written) std::printf("wrote %s\n", path.string().c_str());
    return all_complete ? kExitOk : kExitFailure;
  });
}

}  // namespace meniscus
