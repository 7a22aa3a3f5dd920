#include "meniscus/integration/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "meniscus/case/case.hpp"

namespace meniscus {

double TimeStepLimits::dt() const {
  return std::min({cfl, viscous, surface_tension, speed, acceleration});
}

const char* TimeStepLimits::binding() const {
  const double d = dt();
  if (d == cfl) return "cfl";
  if (d == viscous) return "viscous";
  if (d == surface_tension) return "surface_tension";
  if (d == speed) return "speed";
  return "acceleration";
}

void set_flow_limits(TimeStepLimits& limits, const Case& c, double max_speed,
                     double max_acceleration) {
  const double h = c.smoothing_length();
  limits.speed = c.time.cfl * h / (c.fluid.sound_speed + max_speed);
  limits.acceleration = max_acceleration > 0.0 ? c.time.force * std::sqrt(h / max_acceleration)
                                               : TimeStepLimits::kNoLimit;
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
