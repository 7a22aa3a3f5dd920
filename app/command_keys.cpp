// meniscus keys: every case-file key with its type, default, range and description.
#include <cstdio>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/case/case_schema.hpp"

namespace meniscus {

void register_keys(CLI::App& app, Commands& commands) {
  CLI::App* sub = app.add_subcommand("keys", "List every case-file key: type, default, range, description");
  commands.entries.emplace_back(sub, []() {
    std::printf("%s", describe_schema().c_str());
    return kExitOk;
  });
}

}  // namespace meniscus
