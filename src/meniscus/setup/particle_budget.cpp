#include "meniscus/setup/particle_budget.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "meniscus/setup/shapes.hpp"

namespace meniscus {
namespace {

template <int Dim>
double log10_estimate(const Case& c) {
  const double dx = c.discretization.spacing;
  const double log_dx = std::log10(dx);
  std::vector<double> logs;
  for (const auto& body : c.bodies) {
    const auto shape = Shape<Dim>::from_body(body, dx);
    double log_n = shape.kind() == ShapeKind::kBox
                       ? 0.0
                       : std::log10(Dim == 2 ? std::numbers::pi / 4.0 : std::numbers::pi / 6.0);
    for (int a = 0; a < Dim; ++a) {
      // log10(max(e, 1) + 1/2), e the extent in spacings, without forming e: it overflows for
      // absurd spacings.
      const double log_e = std::log10(2.0 * shape.half_extent()[a]) - log_dx;
      log_n += log_e > 0.0
                   ? log_e + std::log1p(0.5 * std::pow(10.0, -log_e)) / std::numbers::ln10
                   : std::log10(1.5);
    }
    logs.push_back(log_n);
  }
  if (logs.empty()) return -std::numeric_limits<double>::infinity();
  const double largest = *std::max_element(logs.begin(), logs.end());
  if (!std::isfinite(largest)) return largest;
  double sum = 0.0;
  for (const double l : logs) sum += std::pow(10.0, l - largest);
  return largest + std::log10(sum);
}

// 10^log10_value with three significant digits, also beyond the range of a double.
std::string approximately(double log10_value) {
  if (log10_value < 300.0) return fmt::format("{:.3g}", std::pow(10.0, log10_value));
  if (!std::isfinite(log10_value)) return "inf";
  double exponent = std::floor(log10_value);
  double mantissa = std::pow(10.0, log10_value - exponent);
  if (mantissa >= 9.995) {
    mantissa = 1.0;
    exponent += 1.0;
  }
  return fmt::format("{:.3g}e+{:.0f}", mantissa, exponent);
}

constexpr double kLog10GiB = 30.0 * 0.30102999566398120;  // log10(2^30)

}  // namespace

double log10_particle_estimate(const Case& c) {
  return c.dimension == 2 ? log10_estimate<2>(c) : log10_estimate<3>(c);
}

double bytes_per_particle(const Case& c) {
  const int dim = c.dimension;
  const double list = dim == 2 ? kListBytesPerParticle2d : kListBytesPerParticle3d;
  const double reach = c.discretization.smoothing_ratio;
  double bytes = (dim == 2 ? kBytesPerParticle2d : kBytesPerParticle3d) +
                 list * (std::pow(reach, dim) - 1.0);
  if (c.surface.detection_radius > 1.0) {
    bytes += kSecondListCellBytes + list * std::pow(reach * c.surface.detection_radius, dim);
  }
  double frame = 0.0;
  if (c.wants("vtu") || c.wants("csv")) frame = kFrameBytesPerParticle;
  if (dim == 2 && c.wants("png")) frame = kPngBytesPerParticle2d;
  return bytes + frame;
}

double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    double kilobytes = 0.0;
    if (fields >> kilobytes && kilobytes > 0.0) return kilobytes * 1024.0;  // the kernel's kB
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) return static_cast<double>(pages) * static_cast<double>(page_size);
  return 0.0;
}

void check_particle_budget(const Case& c, double available_bytes) {
  const double log_n = log10_particle_estimate(c);
  const double per_particle = bytes_per_particle(c);
  const double log_bytes = log_n + std::log10(per_particle);
  const bool too_big = available_bytes > 0.0 && log_bytes > std::log10(available_bytes);
  const bool too_many = log_n > std::log10(kMaxParticleCount);
  // NaN (cannot happen for a validated case) is refused too.
  if (!too_big && !too_many && !std::isnan(log_n)) return;
  const std::string need =
      fmt::format("the bodies would get about {} particles at spacing {} m, needing about {} GiB "
                  "of memory ({:.0f} B per particle in {}D)",
                  approximately(log_n), c.discretization.spacing,
                  approximately(log_bytes - kLog10GiB), per_particle, c.dimension);
  const std::string limit =
      too_big ? fmt::format("more than the {:.3g} GiB available", available_bytes / std::pow(2.0, 30))
              : fmt::format("more particles than the engine's 32-bit indices can number ({:.0f})",
                            kMaxParticleCount);
  throw CaseError(c.source, "discretization.spacing",
                  need + ", " + limit + ": use a larger spacing or smaller bodies");
}

void check_particle_budget(const Case& c) { check_particle_budget(c, available_memory_bytes()); }

}  // namespace meniscus
