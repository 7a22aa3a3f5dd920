#include <array>
#include <utility>

#include "meniscus/surface/free_surface.hpp"

namespace meniscus {
namespace {

constexpr std::array<std::pair<Reconstruction, const char*>, 3> kNames = {{
    {Reconstruction::kPaper, "paper"},
    {Reconstruction::kHighOrder, "high_order"},
    {Reconstruction::kLeastSquares, "least_squares"},
}};

}  // namespace

const char* reconstruction_name(Reconstruction r) {
  for (const auto& [value, name] : kNames) {
    if (value == r) return name;
  }
  return "unknown";
}

bool reconstruction_from_name(std::string_view name, Reconstruction& out) {
  for (const auto& [value, text] : kNames) {
    if (name == text) {
      out = value;
      return true;
    }
  }
  return false;
}

}  // namespace meniscus
