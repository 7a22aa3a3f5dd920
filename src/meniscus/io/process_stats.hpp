#pragma once
// Memory use of this process, for summary.json and progress lines (Linux /proc; 0 elsewhere).
#include <cstddef>

namespace meniscus {

// Peak resident set size (VmHWM), bytes; 0 when /proc/self/status is unavailable.
std::size_t peak_rss_bytes();
// Current resident set size (VmRSS), bytes; 0 when unavailable.
std::size_t current_rss_bytes();

}  // namespace meniscus
