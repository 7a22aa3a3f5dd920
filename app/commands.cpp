#include "commands.hpp"

namespace meniscus {

int Commands::dispatch() const {
  for (const auto& [sub, action] : entries) {
    if (sub->parsed()) return action();
  }
  return 2;
}

Commands register_commands(CLI::App& app) {
  Commands commands;
  register_run(app, commands);
  register_check(app, commands);
  register_keys(app, commands);
  register_curvature(app, commands);
  register_validate_geometry(app, commands);
  register_analyze(app, commands);
  register_sweep(app, commands);
  register_validate_paper(app, commands);
  return commands;
}

}  // namespace meniscus
