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

}  // namespace meniscus
