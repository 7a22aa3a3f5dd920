// meniscus run [CASE.toml] [--out DIR] [--set KEY=VALUE ...] [--threads N] [--quiet]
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
  commands.entries.emplace_back(sub, [o]() {
    const Case c = o->case_file.empty() ? default_case(o->overrides) : read_case_file(o->case_file, o->overrides);
    RunOptions options;
    options.out_dir = o->out;
    options.threads = o->threads;
    options.progress = o->quiet ? ProgressMode::kQuiet : ProgressMode::kAuto;
    const RunResult result = run_case(c, options);
    if (!result.completed) {
      std::fprintf(stderr, "meniscus: run stopped: %s\n", result.error.c_str());
      return kExitNumerical;
    }
    if (!o->quiet) {
      std::fprintf(stderr, "%s", fmt::format("{} particles, {} steps in {:.2f} s; results in {}\n", result.particles,
                                             result.steps, result.wall_seconds, o->out).c_str());
    }
    return kExitOk;
  });
}

}  // namespace meniscus
