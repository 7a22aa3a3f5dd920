// meniscus check CASE.toml [--set KEY=VALUE ...]: validate and print the resolved case.
#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/integration/time_step.hpp"
#include "meniscus/setup/fill.hpp"

namespace meniscus {

void register_check(CLI::App& app, Commands& commands) {
  struct Options {
    std::string case_file;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("check", "Validate a case and print it resolved, with particle count and dt");
  sub->add_option("case", o->case_file, "Case file (TOML)")->required();
  sub->add_option("--set", o->overrides, "Override a case key, KEY=VALUE (repeatable)");
  commands.entries.emplace_back(sub, [o]() {
    const Case c = read_case_file(o->case_file, o->overrides);
    const std::size_t particles =
        c.dimension == 2 ? fill_bodies<2>(c).owned : fill_bodies<3>(c).owned;
    const TimeStepLimits limits = time_step_limits(c);
    std::printf("%s", describe_case(c).c_str());
    std::printf("%s", fmt::format("# particles: {}\n# dt: {:.6g} s (limits: cfl {:.6g}, viscous {:.6g}, "
                                  "surface tension {:.6g}; {} binds)\n# steps to end: {:.0f}\n",
                                  particles, limits.dt(), limits.cfl, limits.viscous, limits.surface_tension,
                                  limits.binding(), std::ceil(c.time.end / limits.dt())).c_str());
    std::printf("%s: valid\n", o->case_file.c_str());
    return kExitOk;
  });
}

}  // namespace meniscus
