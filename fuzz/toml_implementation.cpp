// toml++ compiled from its headers for the fuzz build (see the top CMakeLists.txt), so that the
// TOML parser is instrumented like the rest: coverage for the fuzzer, ASan and UBSan checks.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
