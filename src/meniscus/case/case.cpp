#include "meniscus/case/case.hpp"

#include <algorithm>

namespace meniscus {

CaseError::CaseError(std::string file, std::string key, std::string reason)
    : std::runtime_error(file + ": " + key + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

bool Case::wants(const std::string& format) const {
  return std::find(output.formats.begin(), output.formats.end(), format) != output.formats.end();
}

bool DomainParams::has_box() const {
  const auto nonzero = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  };
  return nonzero(box_min) || nonzero(box_max);
}

}  // namespace meniscus
