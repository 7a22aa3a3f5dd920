#pragma once
// Drops with surface tension, run in-process for the physics tests: a case built in code with
// physics and geometry only, so that it runs the program's method (case.hpp) as the case files
// do, started as `meniscus run` starts it (the fill, then the relaxation), and the mode-2
// frequency measured the way `meniscus analyze` does (a damped cosine fitted to
// moment_xx - moment_yy).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "meniscus/analysis/damped_fit.hpp"
#include "meniscus/analysis/theory.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/relax.hpp"
#include "meniscus/sim/simulation.hpp"
#include "meniscus/validation/flying_particles.hpp"
#include "shipped_cases.hpp"
#include "test_support.hpp"

namespace meniscus::testing {

// A drop of radius `radius` (m) at spacing dx, at rest unless strain_rate is set (a mode-2
// start from the round drop, v = s (x, -y) / s (x, -y/2, -z/2)), or an ellipse / ellipsoid of
// aspect ratio `aspect` with the same volume when aspect != 1.
inline Case surface_drop_case(int dim, double radius, double dx, double aspect = 1.0,
                              double strain_rate = 0.0, double sigma = 2.5) {
  Case c;  // the program's method
  c.source = "<test>";
  c.name = "drop";
  c.dimension = dim;
  c.fluid = {1000.0, 1.0e-3, 20.0, sigma};
  c.discretization.spacing = dx;
  c.time.end = 1.0;
  BodySpec b;
  b.center.assign(dim, 0.0);
  b.velocity.assign(dim, 0.0);
  b.angular_velocity.assign(dim == 2 ? 1 : 3, 0.0);
  b.strain_rate = strain_rate;
  if (aspect == 1.0) {
    b.shape = dim == 2 ? "circle" : "sphere";
    b.radius = radius;
  } else if (dim == 2) {
    b.shape = "ellipse";
    b.semi_axes = {radius * std::sqrt(aspect), radius / std::sqrt(aspect)};
  } else {
    b.shape = "ellipsoid";
    const double a = radius * std::pow(aspect, 2.0 / 3.0), o = radius / std::pow(aspect, 1.0 / 3.0);
    b.semi_axes = {a, o, o};
  }
  c.bodies = {b};
  apply_method_preset(c);  // the method's choices for this dimension
  return c;
}

struct ModeTwo {
  DampedFit fit;
  double omega_theory = 0.0;
  double rel_error = 0.0;
  ViscousMode exact;               // the exact viscous drop of the same R (theory.hpp)
  long steps = 0, detections = 0;  // of the run
};

// Starts as `meniscus run` does (the fill, then the case's relaxation, if any), runs to `end`
// and fits the mode-2 signal.
template <int Dim>
ModeTwo measure_mode_two(const Case& c, double end) {
  ParticleStore<Dim> start = fill_bodies<Dim>(c);
  relax_bodies<Dim>(c, start);
  Simulation<Dim> sim(c, std::move(start));
  std::vector<double> t, s;
  double volume0 = 0.0;
  while (sim.time() < end * (1.0 - 1e-12)) {
    const auto d = sim.diagnostics();
    if (t.empty()) volume0 = d.volume;
    t.push_back(d.time);
    s.push_back(d.moment[0] - d.moment[1]);
    sim.step(end);
  }
  ModeTwo m;
  m.fit = fit_damped_cosine(t, s);
  m.omega_theory = rayleigh_frequency(Dim, 2, c.fluid.surface_tension, c.fluid.density,
                                      equivalent_radius(Dim, volume0));
  m.rel_error = m.fit.omega / m.omega_theory - 1.0;
  m.exact = viscous_drop_mode(Dim, 2, c.fluid.surface_tension, c.fluid.density, c.fluid.viscosity,
                              equivalent_radius(Dim, volume0));
  m.steps = sim.steps();
  m.detections = sim.detections();
  std::printf(
      "%dD mode 2, %zu particles: omega %.2f +- %.2f rad/s, Rayleigh %.2f, error %+.4f, "
      "damping %.3g 1/s (exact viscous drop %.3g), fit rms %.3f\n",
      Dim, sim.particles().owned, m.fit.omega, m.fit.omega_sigma, m.omega_theory, m.rel_error,
      m.fit.gamma, m.exact.gamma, m.fit.rms_relative);
  return m;
}

// The same for a case file of cases/ as it stands.
template <int Dim>
ModeTwo measure_case_file_mode_two(const char* file, double end,
                                   const std::vector<std::string>& overrides = {}) {
  return measure_mode_two<Dim>(read_shipped_case(file, overrides), end);
}

// Mean pressure of the particles within half the radius, averaged over the last half of the
// run, against the Laplace pressure (dim - 1) sigma / R; and the largest speed reached.
template <int Dim>
inline void expect_laplace_pressure(double radius, double dx, double end) {
  const Case c = surface_drop_case(Dim, radius, dx);
  ParticleStore<Dim> start = fill_bodies<Dim>(c);
  relax_bodies<Dim>(c, start);
  Simulation<Dim> sim(c, std::move(start));
  double sum = 0.0, max_speed = 0.0;
  long samples = 0;
  while (sim.time() < end * (1.0 - 1e-12)) {
    sim.step(end);
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.owned; ++i) max_speed = std::max(max_speed, p.velocity[i].norm());
    if (sim.time() < 0.5 * end) continue;
    double mean = 0.0;
    long n = 0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      if (p.position[i].norm() < 0.5 * radius) {
        mean += p.pressure[i];
        ++n;
      }
    }
    sum += mean / static_cast<double>(n);
    ++samples;
  }
  const double laplace = (Dim - 1) * c.fluid.surface_tension / radius;
  const double pressure = sum / static_cast<double>(samples);
  // Spurious speed against the capillary speed sqrt(sigma / (rho R)).
  const double capillary = std::sqrt(c.fluid.surface_tension / (c.fluid.density * radius));
  std::printf(
      "%dD static drop R = %.0f dx: interior pressure %.1f Pa, Laplace %.1f Pa (%+.2f %%); "
      "largest speed %.3g m/s = %.3f of the capillary speed\n",
      Dim, radius / dx, pressure, laplace, 100.0 * (pressure / laplace - 1.0), max_speed,
      max_speed / capillary);
  EXPECT_NEAR(pressure / laplace, 1.0, 0.05);
}

// Particles flying off the simulation's current state: no other particle within 2 dx, as
// validate-paper counts them in a run's last frame.
template <int Dim>
FlyingParticles flying_particles(const Simulation<Dim>& sim, double dx) {
  FramePositions frame;
  frame.dimension = Dim;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int k = 0; k < Dim; ++k) frame.coordinates.push_back(p.position[i][k]);
  return count_flying_particles(frame, dx);
}

}  // namespace meniscus::testing
