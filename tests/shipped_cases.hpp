#pragma once
// The case files shipped in cases/ of the source tree, read as `meniscus run` reads them.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "meniscus/case/case_reader.hpp"

namespace meniscus::testing {

inline std::filesystem::path shipped_cases_dir() {
  return std::filesystem::path(MENISCUS_SOURCE_DIR) / "cases";
}

// cases/<file>, with `overrides` (KEY=VALUE, as `meniscus run --set` takes them).
inline Case read_shipped_case(std::string_view file,
                              const std::vector<std::string>& overrides = {}) {
  return read_case_file(shipped_cases_dir() / file, overrides);
}

}  // namespace meniscus::testing
