#pragma once
// Small-amplitude theory of a free drop (2D: a liquid cylinder), for scoring oscillating-drop
// runs. `dimension` is 2 or 3; std::invalid_argument otherwise, for a mode n < 2, or for a
// non-positive density, radius or volume.
namespace meniscus {

// Rayleigh (3D) / the 2D analogue, mode n, inviscid:
//   2D omega^2 = n (n^2 - 1) sigma / (rho R^3),  3D omega^2 = n (n - 1) (n + 2) sigma / (rho R^3).
double rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                          double radius);

// Rayleigh's omega for a liquid of finite sound speed c (the weakly compressible fluid the
// scheme solves; linear theory, inviscid). Inside, the potential solves the Helmholtz equation,
// phi ~ f_n(k r) with k = omega / c (f_n = J_n in 2D, the spherical j_n in 3D), so the surface's
// inertia grows and
//   omega^2 = omega_R^2 * (x f_n'(x)) / (n f_n(x)),  x = omega R / c,
// solved for omega by fixed-point iteration. For small x, omega / omega_R - 1 = -x^2 / (4 n (n+1))
// in 2D and -x^2 / (2 n (2n+3)) in 3D. std::invalid_argument also for a non-positive sound
// speed, or where omega_R R / c >= 1 (far from the weakly compressible regime).
double compressible_rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                                       double radius, double sound_speed);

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
