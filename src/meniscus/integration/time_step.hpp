#pragma once
// The three time-step limits of the paper (section 3, after Hu & Adams 2006):
//   CFL               dt <= C_cfl  h / c
//   viscous diffusion dt <= C_visc h^2 / nu,                 nu = mu / rho0
//   surface tension   dt <= C_st   sqrt(rho0 h^3 / (2 pi sigma))
// A limit whose physics is absent (nu = 0, sigma = 0) is infinite. With [time] step_control =
// "adaptive" two limits of the flow are added at every step (Monaghan 1992's pair):
//   speed             dt <= C_cfl  h / (c + max |v|)
//   acceleration      dt <= C_f    sqrt(h / max |a|)
// With "fixed" (the paper's) they stay infinite and dt never changes.
namespace meniscus {

struct Case;

struct TimeStepLimits {
  double cfl;
  double viscous;
  double surface_tension;
  double speed = kNoLimit;
  double acceleration = kNoLimit;
  static constexpr double kNoLimit = 1e300;
  double dt() const;
  const char* binding() const;  // which limit sets dt
};

TimeStepLimits time_step_limits(const Case& c);

// Sets the two flow limits from the largest speed and acceleration (adaptive control).
void set_flow_limits(TimeStepLimits& limits, const Case& c, double max_speed, double max_acceleration);

}  // namespace meniscus
