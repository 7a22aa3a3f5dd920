// meniscus validate-geometry [--out DIR] [--quick]
// The geometry validation report: curvature on circles and spheres against the paper (Figs 6, 8)
// with convergence orders, detection under jitter, and the cost per particle; writes
// DIR/geometry.md, DIR/geometry.json and the two error plots (surface/geometry_validation.hpp).
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/surface/geometry_validation.hpp"

namespace meniscus {

void register_validate_geometry(CLI::App& app, Commands& commands) {
  struct Options {
    std::string out = "docs/validation";
    bool quick = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "validate-geometry",
      "Curvature and detection accuracy against the paper (Figs 6, 8) and under jitter: writes "
      "geometry.md, geometry.json and plots");
  sub->add_option("--out", o->out, "Output folder")->capture_default_str();
  sub->add_flag("--quick", o->quick,
                "Only the two smallest counts per dimension and fewer jitter seeds (seconds)");
  commands.entries.emplace_back(sub, [o]() {
    const GeometryValidationOptions options =
        o->quick ? GeometryValidationOptions::quick_mode() : GeometryValidationOptions::full();
    const GeometryValidation v = run_geometry_validation(options, [](const std::string& line) {
      std::printf("%s\n", line.c_str());
      std::fflush(stdout);
    });
    for (const auto& path : write_geometry_validation(o->out, v)) {
      std::printf("wrote %s\n", path.string().c_str());
    }
    std::printf("%s", fmt::format("validate-geometry: {:.1f} s\n", v.total_seconds).c_str());
    return kExitOk;
  });
}

}  // namespace meniscus
