// meniscus run [CASE.toml] [--out DIR] [--set KEY=VALUE ...] [--threads N] [--quiet]
//              | --resume DIR [--set ...] | --branch CHECKPOINT|DIR --out DIR [--set ...]
#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/sim/run.hpp"

namespace meniscus {

void register_run(CLI::App& app, Commands& commands) {
  struct Options {
    std::string case_file;
    std::string out = "results";
    std::vector<std::string> overrides;
    std::string resume;
    std::string branch;
    int threads = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("run", "Run a case (with no case: the built-in 2D square drop)");
  sub->add_option("case", o->case_file, "Case file (TOML)");
  sub->add_option("--out,-o", o->out, "Output folder")->capture_default_str();
  sub->add_option("--set", o->overrides, "Override a case key, KEY=VALUE (repeatable)");
  sub->add_option("--threads,-t", o->threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--quiet,-q", o->quiet, "No progress output");
  sub->add_option("--resume", o->resume,
                  "Continue the run in this output folder from its newest valid checkpoint "
                  "(--set may change time.end, time.max_steps, time.dt_min, domain.* and output.* only)")
      ->excludes(sub->get_option("case"))
      ->excludes(sub->get_option("--out"));
  sub->add_option("--branch", o->branch,
                  "Start a new run in --out from a checkpoint file, or from the newest valid checkpoint "
                  "of a run folder, with the --set changes (any key but dimension, spacing, density "
                  "and bodies)")
      ->excludes(sub->get_option("case"))
      ->excludes(sub->get_option("--resume"))
      ->needs(sub->get_option("--out"));
  commands.entries.emplace_back(sub, [o]() {
    RunOptions options;
    options.out_dir = o->resume.empty() ? o->out : o->resume;
    options.threads = o->threads;
    options.progress = o->quiet ? ProgressMode::kQuiet : ProgressMode::kAuto;
    RunResult result;
    if (!o->branch.empty()) {
      result = branch_run(o->branch, o->overrides, options);
    } else if (o->resume.empty()) {
      const Case c = o->case_file.empty() ? default_case(o->overrides) : read_case_file(o->case_file, o->overrides);
      result = run_case(c, options);
    } else {
      result = resume_run(o->overrides, options);
    }
    if (!result.completed) {
      std::fprintf(stderr, "meniscus: run stopped: %s\n", result.error.c_str());
      if (!result.checkpoint.empty()) {
        std::fprintf(stderr, "meniscus: checkpoint %s; continue with: meniscus run --resume %s\n",
                     result.checkpoint.c_str(), options.out_dir.c_str());
      }
      return result.stop_signal != 0 ? kExitInterrupted : kExitNumerical;
    }
    if (!o->quiet) {
      std::fprintf(stderr, "%s", fmt::format("{} particles, {} steps in {:.2f} s; results in {}\n", result.particles,
                                             result.steps, result.wall_seconds, options.out_dir.string()).c_str());
    }
    return kExitOk;
  });
}

}  // namespace meniscus
