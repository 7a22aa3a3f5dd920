#pragma once
// The subcommands: each registers its options on the CLI11 app; dispatch() runs the chosen one.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace meniscus {

struct Commands {
  std::vector<std::pair<CLI::App*, std::function<int()>>> entries;
  int dispatch() const;
};

Commands register_commands(CLI::App& app);

// One function per subcommand file.
void register_run(CLI::App& app, Commands& commands);
void register_check(CLI::App& app, Commands& commands);
void register_keys(CLI::App& app, Commands& commands);
void register_curvature(CLI::App& app, Commands& commands);
void register_validate_geometry(CLI::App& app, Commands& commands);
void register_analyze(CLI::App& app, Commands& commands);
void register_sweep(CLI::App& app, Commands& commands);
void register_validate_paper(CLI::App& app, Commands& commands);

}  // namespace meniscus
