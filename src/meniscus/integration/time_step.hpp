#pragma once
// The three time-step limits of the paper (section 3, after Hu & Adams 2006):
//   CFL               dt <= C_cfl  h / c
//   viscous diffusion dt <= C_visc h^2 / nu,                 nu = mu / rho0
//   surface tension   dt <= C_st   sqrt(rho0 h^3 / (2 pi sigma))
// A limit whose physics is absent (nu = 0, sigma = 0) is infinite.
namespace meniscus {

struct Case;

struct TimeStepLimits {
  double cfl;
  double viscous;
  double surface_tension;
  double dt() const;
  const char* binding() const;  // which limit sets dt
};

TimeStepLimits time_step_limits(const Case& c);

}  // namespace meniscus
