#include "meniscus/analysis/theory.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "meniscus/core/ball_radius.hpp"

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

double compressible_rayleigh_frequency(int dimension, int n, double surface_tension, double density,
                                       double radius, double sound_speed) {
  const double omega_r = rayleigh_frequency(dimension, n, surface_tension, density, radius);
  check_positive("sound speed", sound_speed);
  if (!(omega_r * radius < sound_speed)) {
    throw std::invalid_argument(
        fmt::format("drop theory: omega R / c = {}, expected < 1 for the weakly compressible drop",
                    omega_r * radius / sound_speed));
  }
  const auto un = static_cast<unsigned>(n);
  // x f_n'(x) / (n f_n(x)): 1 at x = 0, decreasing; from the recurrences
  // J_n' = (J_{n-1} - J_{n+1}) / 2 and j_n' = j_{n-1} - (n + 1) j_n / x.
  const auto inertia_ratio = [&](double x) {
    if (dimension == 2) {
      const double f = std::cyl_bessel_j(n, x);
      return x * 0.5 * (std::cyl_bessel_j(n - 1, x) - std::cyl_bessel_j(n + 1, x)) / (n * f);
    }
    const double f = std::sph_bessel(un, x);
    return (x * std::sph_bessel(un - 1, x) - (n + 1.0) * f) / (n * f);
  };
  double omega = omega_r;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double next = omega_r * std::sqrt(inertia_ratio(omega * radius / sound_speed));
    if (std::abs(next - omega) <= 1e-15 * omega_r) return next;
    omega = next;
  }
  return omega;
}

double lamb_damping_rate(int dimension, int n, double kinematic_viscosity, double radius) {
  check(dimension, n);
  check_positive("radius", radius);
  const double k = dimension == 2 ? 2.0 * n * (n - 1.0) : (n - 1.0) * (2.0 * n + 1.0);
  return k * kinematic_viscosity / (radius * radius);
}

double ohnesorge_number(double dynamic_viscosity, double density, double surface_tension,
                        double radius) {
  check_positive("density", density);
  check_positive("surface tension", surface_tension);
  check_positive("radius", radius);
  if (!(dynamic_viscosity >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("drop theory: viscosity = {}, expected >= 0", dynamic_viscosity));
  }
  return dynamic_viscosity / std::sqrt(density * surface_tension * radius);
}

namespace {

using Complex = std::complex<double>;

// J_{order+1}(z) / J_order(z) by the modified Lentz method on the continued fraction of the
// recurrence J_{v-1} + J_{v+1} = (2 v / z) J_v:
//   J_{v+1} / J_v = 1 / (2 (v + 1) / z - 1 / (2 (v + 2) / z - ...)).
// It converges for every z != 0, after about |z| terms; the spherical ratio
// j_{n+1} / j_n is that of J at order n + 1/2.
Complex bessel_ratio(double order, Complex z) {
  constexpr double tiny = 1e-300;
  constexpr int max_terms = 1000000;
  Complex f = tiny, c = f, d = 0.0;
  for (int k = 1; k <= max_terms; ++k) {
    const Complex b = 2.0 * (order + k) / z;
    const double a = k == 1 ? 1.0 : -1.0;
    d = b + a * d;
    if (std::abs(d) < tiny) d = tiny;
    c = b + a / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const Complex delta = c * d;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-16) return f;
  }
  throw std::invalid_argument(fmt::format(
      "drop theory: the Bessel ratio at z = {} + {}i did not converge", z.real(), z.imag()));
}

// The characteristic function of viscous_drop_mode in X, Omega2 = Omega^2.
struct Characteristic {
  int dimension;
  int n;
  double a, b, omega2;
  Complex operator()(Complex x2) const {
    const Complex x = std::sqrt(x2);
    const double order = dimension == 3 ? n + 0.5 : n;
    const Complex q = x * bessel_ratio(order, x);
    return x2 * x2 - 2.0 * a * x2 + omega2 - 2.0 * q * (x2 + omega2 / x2) + 2.0 * b * q;
  }
};

// Newton's method with a centred difference for the derivative (the function is analytic).
Complex newton_root(const Characteristic& f, Complex x2) {
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Complex h = 1e-6 * std::abs(x2);
    const Complex derivative = (f(x2 + h) - f(x2 - h)) / (2.0 * h);
    const Complex next = x2 - f(x2) / derivative;
    if (!std::isfinite(next.real()) || !std::isfinite(next.imag())) break;
    if (std::abs(next - x2) <= 1e-13 * std::abs(next)) return next;
    x2 = next;
  }
  throw std::invalid_argument("drop theory: the viscous mode's root did not converge");
}

// X = -s R^2 / nu of the oscillatory mode at Ohnesorge number oh.
Complex viscous_root(int dimension, int n, double oh) {
  const double k = dimension == 2 ? n * (n * n - 1.0) : n * (n - 1.0) * (n + 2.0);
  Characteristic f{
      dimension, n, dimension == 2 ? 2.0 * n * (n - 1.0) : (n - 1.0) * (2.0 * n + 1.0),
      dimension == 2 ? 2.0 * n * (n - 1.0) * (n + 1.0) : 2.0 * n * (n - 1.0) * (n + 2.0), 0.0};
  // Omega = omega0 R^2 / nu = sqrt(k) / Oh. Lamb's root X = A - i Omega to start with, at an Oh
  // where it is close; then steps of 10 % in Oh, each starting from the last root scaled as
  // Omega (X ~ 1 / Oh).
  constexpr double start = 0.01;
  double current = std::min(oh, start);
  f.omega2 = k / (current * current);
  Complex x2 = newton_root(f, Complex(f.a, -std::sqrt(f.omega2)));
  while (current < oh) {
    const double next = std::min(oh, current * 1.1);
    x2 *= current / next;
    current = next;
    f.omega2 = k / (current * current);
    x2 = newton_root(f, x2);
  }
  return x2;
}

}  // namespace

ViscousMode viscous_drop_mode(int dimension, int n, double surface_tension, double density,
                              double dynamic_viscosity, double radius) {
  const double omega0 = rayleigh_frequency(dimension, n, surface_tension, density, radius);
  const double oh = ohnesorge_number(dynamic_viscosity, density, surface_tension, radius);
  if (oh == 0.0) return {omega0, 0.0};
  if (oh > kViscousModeMaxOhnesorge) {
    throw std::invalid_argument(fmt::format(
        "drop theory: Oh = {:.4g} is above {}, near the critical Oh where the mode no longer "
        "oscillates",
        oh, kViscousModeMaxOhnesorge));
  }
  const Complex x2 = viscous_root(dimension, n, oh);
  // s = -X nu / R^2 = -gamma + i omega (the root with omega > 0).
  const double scale = dynamic_viscosity / (density * radius * radius);
  return {std::abs(x2.imag()) * scale, x2.real() * scale};
}

double equivalent_viscosity(int dimension, int n, double surface_tension, double density,
                            double radius, double gamma) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(gamma > 0.0)) return nan;
  const double mu_per_oh = std::sqrt(density * surface_tension * radius);
  const auto rate = [&](double oh) {
    return viscous_drop_mode(dimension, n, surface_tension, density, oh * mu_per_oh, radius).gamma;
  };
  double lo = 0.0, hi = kViscousModeMaxOhnesorge;
  if (gamma > rate(hi)) return nan;
  // Lamb's rate is an upper bound of the exact one, so it brackets the root from below.
  lo = std::min(hi, gamma / lamb_damping_rate(dimension, n, mu_per_oh / density, radius));
  if (rate(lo) > gamma) lo = 0.0;
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-14 * hi; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (rate(mid) < gamma ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * mu_per_oh;
}

double equivalent_radius(int dimension, double volume) {
  check(dimension, 2);
  check_positive("volume", volume);
  return ball_radius(dimension, volume);
}

}  // namespace meniscus
