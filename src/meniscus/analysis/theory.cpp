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
