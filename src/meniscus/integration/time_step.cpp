#include "meniscus/integration/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "meniscus/case/case.hpp"

namespace meniscus {

double TimeStepLimits::dt() const { return std::min({cfl, viscous, surface_tension}); }

const char* TimeStepLimits::binding() const {
  const double d = dt();
  if (d == cfl) return "cfl";
  if (d == viscous) return "viscous";
  return "surface_tension";
}

TimeStepLimits time_step_limits(const Case& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double h = c.smoothing_length();
  const double rho0 = c.fluid.density;
  const double nu = c.fluid.viscosity / rho0;
  const double sigma = c.fluid.surface_tension;
  TimeStepLimits limits{};
  limits.cfl = c.time.cfl * h / c.fluid.sound_speed;
  limits.viscous = nu > 0.0 ? c.time.viscous * h * h / nu : kInf;
  limits.surface_tension =
      sigma > 0.0 ? c.time.surface_tension_limit * std::sqrt(rho0 * h * h * h / (2.0 * std::numbers::pi * sigma))
                  : kInf;
  return limits;
}

}  // namespace meniscus
