#pragma once
// Small-amplitude theory of a free drop (2D: a liquid cylinder), for scoring oscillating-drop
// runs. `dimension` is 2 or 3; std::invalid_argument otherwise, for a mode n < 2, or for a
// non-positive density, radius or volume.
namespace meniscus {

// Rayleigh (3D) / the 2D analogue, mode n, inviscid:
//   2D omega^2 = n (n^2 - 1) sigma / (rho R^3),  3D omega^2 = n (n - 1) (n + 2) sigma / (rho R^3).
double rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                          double radius);

// Amplitude damping rate of mode n at weak viscosity, nu = mu / rho the kinematic viscosity:
//   3D (Lamb) gamma = (n - 1) (2n + 1) nu / R^2,
//   2D        gamma = 2 n (n - 1) nu / R^2,
// both the irrotational (potential-flow dissipation) limit that neglects the boundary layer at
// the free surface, valid when the viscous length sqrt(nu / omega) is much smaller than R.
double lamb_damping_rate(int dimension, int n, double kinematic_viscosity, double radius);

// The radius of the disc (2D, V an area) or ball (3D) of volume V:
//   2D R = sqrt(V / pi), 3D R = cbrt(3 V / (4 pi)).
double equivalent_radius(int dimension, double volume);

}  // namespace meniscus
