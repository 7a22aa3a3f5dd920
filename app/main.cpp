// meniscus: the command line. Errors are caught here, once, and turned into a message on
// stderr and an exit code (see exit_codes.hpp).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/case/case.hpp"
#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/checkpoint.hpp"
#include "meniscus/sim/simulation.hpp"

int main(int argc, char** argv) {
  using namespace meniscus;
  CLI::App app{"Meniscus: surface tension in 2D and 3D SPH (Zhang 2010, with free-surface detection)"};
  app.set_version_flag("--version", fmt::format("meniscus {} ({})", kVersion, kGitRevision));
  app.require_subcommand(1);
  auto commands = register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  try {
    return commands.dispatch();
  } catch (const CaseError& e) {
    std::fprintf(stderr, "meniscus: error: %s\n", e.what());
    return kExitBadCase;
  } catch (const CheckpointError& e) {
    std::fprintf(stderr, "meniscus: cannot resume: %s\n", e.what());
    return kExitBadCheckpoint;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "meniscus: run stopped: %s\n", e.what());
    return kExitNumerical;
  } catch (const IoError& e) {
    std::fprintf(stderr, "meniscus: I/O error: %s\n", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "meniscus: error: %s\n", e.what());
    return kExitFailure;
  }
}
