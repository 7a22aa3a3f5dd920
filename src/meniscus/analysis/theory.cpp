#include "meniscus/analysis/theory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace meniscus {
namespace {

void check(int dimension, int n) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument(
        fmt::format("drop theory: dimension {}, expected 2 or 3", dimension));
  }
  if (n < 2) throw std::invalid_argument(fmt::format("drop theory: mode {}, expected n >= 2", n));
}

void check_positive(const char* what, double value) {
  if (!(value > 0.0))
    throw std::invalid_argument(fmt::format("drop theory: {} = {}, expected > 0", what, value));
}

}  // namespace

double rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                          double radius) {
  check(dimension, n);
  check_positive("density", density);
  check_positive("radius", radius);
  const double k = dimension == 2 ? n * (n * n - 1.0) : n * (n - 1.0) * (n + 2.0);
  return std::sqrt(k * surface_tension / (density * radius * radius * radius));
}

double compressible_rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                                       double radius, double sound_speed) {
  const double omega_r = rayleigh_frequency(dimension, n, surface_tension, density, radius);
  check_positive("sound speed", sound_speed);
  if (!(omega_r * radius < sound_speed)) {
    throw std::invalid_argument(
        fmt::format("drop theory: omega R / c = {}, expected < 1 for the weakly compressible drop",
                    omega_r * radius / sound_speed));
  }
  const auto un = static_cast<unsigned>(n);
  // x f_n'(x) / (n f_n(x)): 1 at x = 0, decreasing; from the recurrences
  // J_n' = (J_{n-1} - J_{n+1}) / 2 and j_n' = j_{n-1} - (n + 1) j_n / x.
  const auto inertia_ratio = [&](double x) {
    if (dimension == 2) {
      const double f = std::cyl_bessel_j(n, x);
      return x * 0.5 * (std::cyl_bessel_j(n - 1, x) - std::cyl_bessel_j(n + 1, x)) / (n * f);
    }
    const double f = std::sph_bessel(un, x);
    return (x * std::sph_bessel(un - 1, x) - (n + 1.0) * f) / (n * f);
  };
  double omega = omega_r;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double next = omega_r * std::sqrt(inertia_ratio(omega * radius / sound_speed));
    if (std::abs(next - omega) <= 1e-15 * omega_r) return next;
    omega = next;
  }
  return omega;
}

double lamb_damping_rate(int dimension, int n, double kinematic_viscosity, double radius) {
  check(dimension, n);
  check_positive("radius", radius);
  const double k = dimension == 2 ? 2.0 * n * (n - 1.0) : (n - 1.0) * (2.0 * n + 1.0);
  return k * kinematic_viscosity / (radius * radius);
}

double equivalent_radius(int dimension, double volume) {
  check(dimension, 2);
  check_positive("volume", volume);
  return dimension == 2 ? std::sqrt(volume / std::numbers::pi)
                        : std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
}

}  // namespace meniscus
