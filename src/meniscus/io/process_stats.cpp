#include "meniscus/io/process_stats.hpp"

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace meniscus {
namespace {

// Reads a "Key:   1234 kB" line of /proc/self/status.
std::size_t status_kilobytes(std::string_view key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.size() > key.size() && line.compare(0, key.size(), key) == 0 &&
        line[key.size()] == ':') {
      std::istringstream fields(line.substr(key.size() + 1));
      std::size_t value = 0;
      std::string unit;
      fields >> value >> unit;
      // The kernel always reports kB (1024 bytes) here.
      return unit == "kB" ? value * 1024 : value;
    }
  }
  return 0;
}

}  // namespace

std::size_t peak_rss_bytes() { return status_kilobytes("VmHWM"); }
std::size_t current_rss_bytes() { return status_kilobytes("VmRSS"); }

}  // namespace meniscus
