// Fuzz target of the case reader: TOML text, then optionally a line "%%" and one --set override
// "KEY=VALUE" per line. A bad case must be refused with a CaseError and nothing else; a case
// that is accepted must survive the round trip through resolved_case_toml unchanged.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "meniscus/case/case.hpp"
#include "meniscus/case/case_reader.hpp"

namespace {

constexpr const char* kSource = "<fuzz>";

struct Input {
  std::string_view toml;
  std::vector<std::string> overrides;
};

Input split(std::string_view text) {
  Input in{text, {}};
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    if (text.substr(at, end - at) == "%%") {
      in.toml = text.substr(0, at);
      std::string_view rest = end < text.size() ? text.substr(end + 1) : std::string_view();
      while (!rest.empty()) {
        const std::size_t eol = std::min(rest.find('\n'), rest.size());
        in.overrides.emplace_back(rest.substr(0, eol));
        rest.remove_prefix(std::min(eol + 1, rest.size()));
      }
      break;
    }
    at = end + 1;
  }
  return in;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Input in = split(std::string_view(reinterpret_cast<const char*>(data), size));
  meniscus::Case c;
  try {
    c = meniscus::read_case_text(in.toml, kSource, in.overrides);
  } catch (const meniscus::CaseError&) {
    return 0;  // refused: the expected outcome for most inputs
  }
  const std::string resolved = meniscus::resolved_case_toml(c);
  try {
    if (meniscus::read_case_text(resolved, kSource) == c) return 0;
    std::fprintf(stderr, "round trip: the resolved case reads back different:\n%s\n",
                 resolved.c_str());
  } catch (const meniscus::CaseError& e) {
    std::fprintf(stderr, "round trip: the resolved case is refused: %s\n%s\n", e.what(),
                 resolved.c_str());
  }
  std::abort();
}
