#pragma once
// Eq (5): weakly compressible equation of state p = c^2 (rho - rho0).
namespace meniscus {

inline double pressure_from_density(double rho, double rest_density, double sound_speed) {
  return sound_speed * sound_speed * (rho - rest_density);
}

// Specific compression energy e(rho) with de = p / rho^2 drho and e(rho0) = 0:
// e = c^2 (ln(rho / rho0) + rho0 / rho - 1) >= 0. With it, kinetic plus compression energy is
// what the inviscid scheme conserves, so tests can check that dissipation never adds energy.
double compression_energy_per_mass(double rho, double rest_density, double sound_speed);

}  // namespace meniscus
