#include "meniscus/case/sound_speed.hpp"

#include <algorithm>
#include <cmath>

namespace meniscus {
namespace {

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// The largest distance from the centre to a point of the body.
double reach(const BodySpec& b) {
  if (!b.semi_axes.empty()) return *std::max_element(b.semi_axes.begin(), b.semi_axes.end());
  if (!b.size.empty()) return 0.5 * norm(b.size);
  return b.radius;
}

}  // namespace

double body_speed(const BodySpec& b) {
  // Strain v = s (x, -y) in 2D and s (x, -y/2, -z/2) in 3D: at most |s| times the distance.
  return norm(b.velocity) + (norm(b.angular_velocity) + std::abs(b.strain_rate)) * reach(b);
}

SoundSpeedScales sound_speed_scales(const Case& c) {
  SoundSpeedScales s;
  for (const BodySpec& b : c.bodies) s.body_speed = std::max(s.body_speed, body_speed(b));
  s.capillary_speed =
      std::sqrt(c.fluid.surface_tension / (c.fluid.density * c.discretization.spacing));
  return s;
}

}  // namespace meniscus
