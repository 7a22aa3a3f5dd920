#pragma once
// Reading a case: TOML text -> overrides (--set) -> validation against the key table
// (case_schema.hpp) -> geometry checks and the particle budget (setup/fill.hpp,
// setup/particle_budget.hpp) -> Case. Every problem is a CaseError "FILE: KEY: REASON", so a
// bad case is refused before anything is computed, allocated or written.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "meniscus/case/case.hpp"

namespace meniscus {

// `overrides` are "KEY=VALUE" strings from --set: KEY a dotted path (fluid.surface_tension,
// body.0.velocity or body[0].velocity), VALUE a TOML value (1.0, [0.5, 0], "box"; a bare word
// such as box is taken as a string). They replace the file's value before validation.
Case read_case_file(const std::filesystem::path& file,
                    const std::vector<std::string>& overrides = {});

// `source_name` names the text in error messages and becomes Case::source.
Case read_case_text(std::string_view toml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides = {});

// The built-in default case: cases/square_drop_2d.toml, embedded at configure time.
Case default_case(const std::vector<std::string>& overrides = {});
inline constexpr const char* kDefaultCaseSource = "<built-in default: square_drop_2d>";
// Its TOML text.
std::string_view default_case_text();

// The resolved case as TOML, every key with its value (defaults included), floats printed
// round-trip exact: read_case_text reads it back to an identical Case. Written beside results.
std::string resolved_case_toml(const Case& c);

// One line per key, "key = value  # unit, description", "(default)" where the value is the
// default; for `meniscus check`.
std::string describe_case(const Case& c);

}  // namespace meniscus
