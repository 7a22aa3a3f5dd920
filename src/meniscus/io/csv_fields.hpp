#pragma once
// Splitting the comma-separated lines this project writes (diagnostics.csv, CSV frames) back
// into fields, for the readers of run folders (analysis, validation). No quoting: our CSV
// never quotes.
#include <string_view>
#include <vector>

namespace meniscus {

// `s` without leading blanks and trailing blanks / carriage return.
inline std::string_view trim_field(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The trimmed fields of one line (one empty field for an empty line).
inline std::vector<std::string_view> split_csv_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim_field(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace meniscus
