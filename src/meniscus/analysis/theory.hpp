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

// The Ohnesorge number of a drop, Oh = mu / sqrt(rho sigma R) (mu dynamic): viscous against
// capillary forces. The exact viscous mode below depends on the drop only through Oh.
double ohnesorge_number(double dynamic_viscosity, double density, double surface_tension,
                        double radius);

// Mode n of a viscous drop (2D: a liquid cylinder) in vacuum, from the exact linear theory: the
// amplitude goes as exp(-gamma t) cos(omega t).
struct ViscousMode {
  double omega = 0.0;  // rad/s
  double gamma = 0.0;  // 1/s
};

// The normal mode's complex rate s = -gamma + i omega from the exact characteristic equation
// (3D: Reid 1960, Chandrasekhar 1961, section 98; 2D: the free viscous cylinder derived the same
// way, potential part r^n plus vortical part J_n(k r), k^2 = -s / nu). With nu = mu / rho,
// X = -s R^2 / nu, Omega = omega0 R^2 / nu (omega0 Rayleigh's) and, x^2 = X,
//   Q = x j_{n+1}(x) / j_n(x)  (3D, spherical Bessel),   Q = x J_{n+1}(x) / J_n(x)  (2D),
// the modes are the roots of
//   X^2 - 2 A X + Omega^2 - 2 Q (X + Omega^2 / X) + 2 B Q = 0,
//   3D: A = (n - 1)(2n + 1), B = 2 n (n - 1)(n + 2);   2D: A = 2 n (n - 1), B = 2 n (n - 1)(n + 1).
// As Oh -> 0 it gives Rayleigh's omega0 and Lamb's rate A nu / R^2 (lamb_damping_rate), which
// overstates the damping by 5 % at Oh = 0.01 and 19 % at Oh = 0.1. Q (even in x, so either root
// of X serves) is summed as the continued fraction of the Bessel ratio, which converges for
// every complex x; the root is followed by Newton's method from Lamb's value, continued in Oh
// from Oh = 0.01 upward. mu = 0 gives {omega0, 0}. std::invalid_argument also for a negative
// viscosity, or for Oh above kViscousModeMaxOhnesorge (near the critical Oh, 0.766 in 3D and
// 0.845 in 2D, where the oscillatory root meets the overdamped ones and no oscillation is left).
inline constexpr double kViscousModeMaxOhnesorge = 0.6;
ViscousMode viscous_drop_mode(int dimension, int n, double surface_tension, double density,
                              double dynamic_viscosity, double radius);

// The dynamic viscosity mu whose exact mode n (viscous_drop_mode) decays at the rate `gamma`:
// the viscosity a simulated drop's fitted damping stands for. NaN when gamma <= 0 or beyond the
// rate at kViscousModeMaxOhnesorge. Found by bisection in Oh (the rate grows with it).
double equivalent_viscosity(int dimension, int n, double surface_tension, double density,
                            double radius, double gamma);

// The radius of the disc (2D, V an area) or ball (3D) of volume V (ball_radius), checked:
// throws std::invalid_argument for a dimension other than 2 or 3 or a volume not above 0.
double equivalent_radius(int dimension, double volume);

}  // namespace meniscus
