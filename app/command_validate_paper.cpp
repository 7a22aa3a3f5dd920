// meniscus validate-paper [--out DIR] [--quick] [--jobs J] [--only NAME,...] [--keep-runs RUNS]
//                         [--cases DIR] [--rerun] [--dry-run]
// Section 3 of the paper reproduced from the case files: plans the runs
// (validation/paper_validation.hpp), prints the plan, runs each as a child `meniscus run` in
// RUNS/NAME (its output in log.txt there), at most J at a time, longest first, reusing a folder
// that already holds a complete run of the same resolved case and continuing (run --resume) one
// that holds an interrupted run of it with a checkpoint; then collects every run and
// writes DIR/dynamics.md, DIR/dynamics.json and the figures under DIR/dynamics/. A failed run
// is reported, never stops the others. Exit 1 when any run failed.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/validation/paper_validation.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string out = "docs/validation";
  std::string runs = "results/validate-paper";
  std::string cases = "cases";
  bool quick = false;
  bool rerun = false;
  bool dry_run = false;
  int jobs = 0;  // 0: cores
  std::vector<std::string> only;
};

void say(const std::string& text) {
  std::printf("%s", text.c_str());
  std::fflush(stdout);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The command line as it would be typed again (defaults left out).
std::string command_text(const Options& o, const Options& defaults) {
  std::string c = "meniscus validate-paper";
  if (o.out != defaults.out) c += " --out " + o.out;
  if (o.quick) c += " --quick";
  if (o.jobs > 0) c += fmt::format(" --jobs {}", o.jobs);
  if (!o.only.empty()) c += fmt::format(" --only {}", fmt::join(o.only, ","));
  if (o.runs != defaults.runs) c += " --keep-runs " + o.runs;
  if (o.cases != defaults.cases) c += " --cases " + o.cases;
  if (o.rerun) c += " --rerun";
  if (o.dry_run) c += " --dry-run";
  return c;
}

struct Pending {
  std::size_t index;  // into the plan
  fs::path dir;
  bool resume = false;  // continue the interrupted run in `dir` from its checkpoint
};

// Runs `pending` (longest first), `jobs` at a time; exit codes into `exit_codes`.
void run_all(const std::vector<PaperRunSpec>& plan, std::vector<Pending> pending, int jobs,
             std::vector<int>& exit_codes) {
  std::stable_sort(pending.begin(), pending.end(), [&](const Pending& a, const Pending& b) {
    return plan[a.index].estimated_seconds() > plan[b.index].estimated_seconds();
  });
  run_children(
      pending.size(), jobs,
      [&](std::size_t i) {
        const Pending& p = pending[i];
        const PaperRunSpec& s = plan[p.index];
        std::vector<std::string> args;
        if (p.resume) {
          args = {"run", "--resume", p.dir.string()};
        } else {
          args = {"run", s.case_file.string()};
          for (const auto& o : s.overrides) args.insert(args.end(), {"--set", o});
          args.insert(args.end(), {"--out", p.dir.string()});
        }
        args.insert(args.end(), {"--threads", "1", "--quiet"});
        // A resumed run's log goes on after the interrupted part's.
        return ChildJob{std::move(args), p.dir / "log.txt", p.resume};
      },
      [&](std::size_t i) {
        say(fmt::format("{} {}\n", pending[i].resume ? "resumed" : "started",
                        plan[pending[i].index].name));
      },
      [&](std::size_t i, int exit_code, double seconds, std::size_t done) {
        const Pending& p = pending[i];
        exit_codes[p.index] = exit_code;
        const PaperRunSpec& s = plan[p.index];
        say(fmt::format(
            "[{}/{}] {}: {} in {:.0f} s (estimated {:.0f} s)\n", done, pending.size(), s.name,
            exit_code == 0
                ? std::string("complete")
                : fmt::format("failed (exit {}), see {}", exit_code, (p.dir / "log.txt").string()),
            seconds, s.estimated_seconds()));
      });
}

}  // namespace

void register_validate_paper(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "validate-paper",
      "Section 3 of the paper (oscillating drops, square and cube, collisions) from the case "
      "files: runs them in parallel and writes dynamics.md, dynamics.json and figures");
  sub->add_option("--out", o->out, "Report folder")->capture_default_str();
  sub->add_flag("--quick", o->quick,
                "3D oscillating drop at sigma = 2.5 only, no 12878-particle 2D drop, 3D cube "
                "and collisions cut to a third of their end times (a complete full-length run "
                "of one already in --keep-runs is used instead)");
  sub->add_option("--jobs,-j", o->jobs, "Runs at a time (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--only", o->only, "Only these groups (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember(paper_validation_groups()));
  sub->add_option("--keep-runs", o->runs,
                  "Folder of the run folders; a complete run of the same resolved case there is "
                  "reused, an interrupted one resumed from its newest checkpoint")
      ->capture_default_str();
  sub->add_option("--cases", o->cases,
                  "Folder of the case files (relative to the working directory)")
      ->capture_default_str();
  sub->add_flag("--rerun", o->rerun,
                "Run every case from the start even when a matching complete or interrupted run "
                "exists");
  sub->add_flag("--dry-run", o->dry_run,
                "Print the plan (runs, estimated cost, which would be reused) and stop");
  commands.entries.emplace_back(sub, [o]() {
    const auto t0 = Clock::now();
    PaperPlanOptions plan_options;
    plan_options.cases_dir = o->cases;
    plan_options.quick = o->quick;
    plan_options.only = o->only;
    const std::vector<std::string> groups = selected_paper_groups(plan_options);
    // Not const: a shortened run may be swapped for its complete full-length one below.
    std::vector<PaperRunSpec> plan = plan_paper_validation(plan_options);
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = o->jobs > 0 ? o->jobs : cores;
    const fs::path runs_dir = o->runs;
    say(fmt::format("validate-paper{}: groups {}; runs in {}, report in {}\n",
                    o->quick ? " (quick)" : "", fmt::join(groups, ", "), runs_dir.string(),
                    o->out));

    std::vector<int> exit_codes(plan.size(), 0);
    std::vector<bool> reused(plan.size(), false);
    std::vector<Pending> pending;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const fs::path dir = paper_run_dir(runs_dir, plan[i]);
      std::string why;
      if (!o->rerun && reusable_run(plan[i], dir, &why)) {
        reused[i] = true;
      } else if (!o->rerun && plan[i].shortened) {
        // A complete full-length run beats a shortened one.
        PaperRunSpec full = full_length(plan[i]);
        reused[i] = reusable_run(full, dir);
        if (reused[i]) plan[i] = std::move(full);
      }
      if (!reused[i]) {
        std::optional<fs::path> checkpoint;
        if (!o->rerun) checkpoint = resumable_run(plan[i], dir);
        if (checkpoint) {
          say(fmt::format("interrupted {}: to resume from {}\n", dir.string(),
                          checkpoint->string()));
        }
        pending.push_back({i, dir, checkpoint.has_value()});
      }
    }
    // The plan: what is to run (the reused ones cost nothing).
    std::vector<PaperRunSpec> to_run;
    for (const Pending& p : pending) to_run.push_back(plan[p.index]);
    say(paper_plan_text(plan, jobs));
    if (pending.size() < plan.size()) {
      for (std::size_t i = 0; i < plan.size(); ++i) {
        if (reused[i]) {
          say(fmt::format("reused {} (complete, same resolved case)\n",
                          paper_run_dir(runs_dir, plan[i]).string()));
        }
      }
      say(fmt::format("{} of {} runs to do: about {:.0f} s of wall time at {} at a time\n",
                      pending.size(), plan.size(), estimated_wall_seconds(to_run, jobs), jobs));
    }
    if (o->dry_run) return kExitOk;
    run_all(plan, pending, jobs, exit_codes);

    PaperValidation v;
    v.options = plan_options;
    v.groups = groups;
    v.runs_dir = runs_dir;
    v.jobs = jobs;
    v.command = command_text(*o, Options{});
    v.date = utc_now();
    bool all_complete = true;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      v.runs.push_back(
          collect_paper_run(plan[i], paper_run_dir(runs_dir, plan[i]), exit_codes[i], reused[i]));
      all_complete = all_complete && v.runs.back().completed;
    }
    v.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto written = write_paper_validation(o->out, v);
    say(paper_summary_text(v));
    for (const auto& path : written) say(fmt::format("wrote {}\n", path.string()));
    return all_complete ? kExitOk : kExitFailure;
  });
}

}  // namespace meniscus
