// The energy budget of the surface force (diagnostics.csv: surface_work, surface_energy): the
// interface area it is measured with, and a reduced 3D head-on collision in which the force
// must not do more work than the surface energy the merger releases. And the viscous term's
// (viscous_work): none in solid-body rotation, the decay of a Gaussian vortex, the balance of a
// viscous drop with surface tension, and its independence of the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "drop_dynamics_support.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/setup/rest_masses.hpp"
#include "meniscus/sim/simulation.hpp"
#include "shipped_cases.hpp"
#include "test_support.hpp"

namespace meniscus {
namespace {

using testing::surface_drop_case;

// The measured area of a round drop against the circle / sphere through its surface particles
// (their mean distance from the centre): the patches must tile the layer they sit on.
template <int Dim>
void expect_round_drop_area(double radius, double dx, double tolerance) {
  const Case c = surface_drop_case(Dim, radius, dx);
  Simulation<Dim> sim(c, fill_bodies<Dim>(c));
  const auto& p = sim.particles();
  double mean_radius = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    if (!p.surface[i]) continue;
    mean_radius += p.position[i].norm();
    ++n;
  }
  mean_radius /= static_cast<double>(n);
  const double layer = Dim == 2 ? 2.0 * std::numbers::pi * mean_radius
                                : 4.0 * std::numbers::pi * mean_radius * mean_radius;
  const double area = sim.diagnostics().surface_energy / c.fluid.surface_tension;
  std::printf("%dD drop R = %.0f dx: measured area %.6g, layer through the surface particles "
              "%.6g (%+.2f %%), %zu surface particles\n",
              Dim, radius / dx, area, layer, 100.0 * (area / layer - 1.0), n);
  EXPECT_NEAR(area / layer, 1.0, tolerance);
}

TEST(EnergyBudget, MeasuredAreaOfARoundDropIsTheLengthOfItsSurfaceLayer2d) {
  expect_round_drop_area<2>(4e-3, 2.5e-4, 0.01);
}

TEST(EnergyBudget, MeasuredAreaOfARoundDropIsTheAreaOfItsSurfaceLayer3d) {
  expect_round_drop_area<3>(3e-3, 2.5e-4, 0.02);
}

TEST(EnergyBudget, NoSurfaceWorkWithoutSurfaceTension) {
  Case c = surface_drop_case(2, 2e-3, 2.5e-4);
  c.fluid.surface_tension = 0.0;
  Simulation<2> sim(c, fill_bodies<2>(c));
  for (int s = 0; s < 5; ++s) sim.step();
  EXPECT_EQ(sim.diagnostics().surface_work, 0.0);
  EXPECT_EQ(sim.diagnostics().surface_energy, 0.0);
}

// The 3D head-on collision case at twice its spacing (2062 particles), to 3.5 ms: contact at
// 1.3 ms, then the neck opens and the merged drop spreads into a disc. Merging releases surface
// energy; the surface force may convert it to motion, not make more. With the paper's coverage
// radius (r = h, --set surface.detection_radius=1; measured at 20 m/s) this run fails all three
// bounds: the surface force does 1.0e-4 J while only 7.8e-6 J is released (packing holes inside
// the drops flagged as surface, Eq 7 acting on them), and the kinetic energy reaches 1.05e-4 J.
// With the case file's r = 1.3 h and 80 m/s: 7.28e-5 J of work against 7.26e-5 J released,
// kinetic energy 9.89e-5 J.
TEST(EnergyBudget, SurfaceForceDoesNoMoreWorkThanTheMergerReleases3d) {
  const Case c = testing::read_shipped_case(
      "collision_head_on_3d.toml",
      {"discretization.spacing=5.97e-4", "body[0].center=[0.0, -4.5955e-3, 0.0]",
       "body[1].center=[0.0, 4.5955e-3, 0.0]"});
  Simulation<3> sim(c, fill_bodies<3>(c));
  const auto d0 = sim.diagnostics();
  const double end = 3.5e-3;
  while (sim.time() < end * (1.0 - 1e-12)) sim.step(end);
  const auto d = sim.diagnostics();
  const double released = d0.surface_energy - d.surface_energy;
  std::printf("3D head-on collision, %zu particles, to %.1f ms: surface work %.4g J, surface "
              "energy released %.4g J (of %.4g J), kinetic energy %.4g -> %.4g J\n",
              sim.particles().owned, 1e3 * end, d.surface_work, released, d0.surface_energy,
              d0.kinetic_energy, d.kinetic_energy);
  // The drops merge: the area falls (the merged sphere has 79 % of the two spheres' area).
  EXPECT_GT(released, 0.1 * (1.0 - std::pow(2.0, -1.0 / 3.0)) * d0.surface_energy);
  EXPECT_LT(d.surface_work, 1.1 * released);
  EXPECT_LT(d.kinetic_energy, d0.kinetic_energy + 1.1 * released);
}

TEST(EnergyBudget, NoViscousWorkWithoutViscosity) {
  Case c = surface_drop_case(2, 2e-3, 2.5e-4, 1.5);
  c.fluid.viscosity = 0.0;
  Simulation<2> sim(c, fill_bodies<2>(c));
  for (int s = 0; s < 5; ++s) sim.step();
  EXPECT_EQ(sim.diagnostics().viscous_work, 0.0);
}

// A disc (ball) of water at rest density (a lattice with rest masses, the summation density, no
// XSPH: the inviscid scheme is then variational) spinning about z as v = Omega(r) e_z x x, r the
// distance from the centre: Omega = omega exp(-r^2 / core^2), or omega with core = 0 (solid-body
// rotation). mu = 0.1 Pa s and the corrected gradient of the case files.
template <int Dim>
Simulation<Dim> spinning_drop(double radius_in_dx, double omega, double core) {
  Case c = testing::water_case(Dim);
  c.fluid.viscosity = 0.1;
  c.discretization.xsph_epsilon = 0.0;
  c.discretization.viscous_gradient = "corrected";
  auto store = testing::lattice_drop<Dim>(c.discretization.spacing, radius_in_dx, c.fluid.density, 0.0);
  set_rest_masses(store, c.smoothing_length(), c.fluid.density);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const Vec<Dim> x = store.position[i];
    const double spin = core > 0.0 ? omega * std::exp(-x.squaredNorm() / (core * core)) : omega;
    store.velocity[i] = Vec<Dim>::Zero();
    store.velocity[i][0] = -spin * x[1];
    store.velocity[i][1] = spin * x[0];
  }
  return Simulation<Dim>(c, std::move(store));
}

struct SpinDown {
  // Kinetic plus compression energy at t = 0, J (J/m in 2D): the kinetic energy but for round-off.
  double energy0 = 0.0;
  double kinetic = 0.0, compression = 0.0, viscous_work = 0.0, time = 0.0;  // at the end
  // (kinetic + compression - viscous_work) / energy0 - 1 at the end: what the scheme conserves.
  double drift() const { return (kinetic + compression - viscous_work) / energy0 - 1.0; }
};

template <int Dim>
SpinDown spin_down(Simulation<Dim>& sim, int steps) {
  SpinDown r;
  const auto d0 = sim.diagnostics();
  r.energy0 = d0.kinetic_energy + d0.compression_energy;
  EXPECT_EQ(d0.viscous_work, 0.0);
  for (int k = 0; k < steps; ++k) sim.step();
  const auto d = sim.diagnostics();
  r.kinetic = d.kinetic_energy;
  r.compression = d.compression_energy;
  r.viscous_work = d.viscous_work;
  r.time = d.time;
  return r;
}

// Solid-body rotation has no strain and so no dissipation; the corrected gradient (Eq 6,
// viscous_stress.hpp) is exact for it on the free surface too. Rim speed 0.1 m/s, 300 steps
// (0.94 ms). Measured |W_v| / KE0: 4.7e-6 in 2D (R = 12 dx) and 2.3e-4 in 3D (R = 6 dx). That
// is not the scheme's: a spinning ball flattens (no pressure p(s) = rho Omega^2 s^2 / 2 + C
// vanishes on a sphere), and the flattening's strain dissipates about (5/3) nu Omega^2 t^3 / R^2
// of KE0, 2.7e-4 here (the measured value scales as Omega^2). The plain gradient, which sees a
// rotation as a strain where the surface cuts the kernel, dissipates 1.1e-3 (2D) and 1.0e-2 (3D).
TEST(EnergyBudget, NoViscousWorkInSolidBodyRotation) {
  const double speed = 0.1, dx = 2.5e-4;
  auto disc = spinning_drop<2>(12.0, speed / (12.0 * dx), 0.0);
  const SpinDown r2 = spin_down(disc, 300);
  auto ball = spinning_drop<3>(6.0, speed / (6.0 * dx), 0.0);
  const SpinDown r3 = spin_down(ball, 300);
  std::printf("solid-body rotation, W_v / KE0: 2D %.3e, 3D %.3e; kinetic + compression - W_v "
              "drift 2D %.2e, 3D %.2e\n", r2.viscous_work / r2.energy0,
              r3.viscous_work / r3.energy0, r2.drift(), r3.drift());
  EXPECT_LE(r2.viscous_work, 0.0);
  EXPECT_LE(r3.viscous_work, 0.0);
  EXPECT_LT(-r2.viscous_work, 1e-5 * r2.energy0);
  EXPECT_LT(-r3.viscous_work, 5e-4 * r3.energy0);
}

// A Gaussian vortex, Omega = omega exp(-r^2 / a), a = core^2, in an unbounded incompressible
// fluid keeps its form as it diffuses, with a -> a + 4 nu t (2D: the axial vorticity is a
// Gaussian's Laplacian; 3D: each component of Omega(r) e_z x x is x or y times a Gaussian, which
// diffuses as in five dimensions). So KE(t) = KE0 (1 + 4 nu t / a)^(-(dim + 2) / 2), at first
// -8 nu / a KE0 per second in 2D and -10 nu / a KE0 in 3D, and the energy lost is the heat:
// W_v = KE(t) - KE0. The drop's radius is 3 cores, where the swirl is 3 e^-9 of omega core; the
// peak speed 0.1 m/s is Mach 0.005 (the values below do not change at 0.05 m/s).
double vortex_viscous_work(int dim, double energy0, double nu, double t, double core) {
  return energy0 * (std::pow(1.0 + 4.0 * nu * t / (core * core), -(dim + 2) / 2.0) - 1.0);
}

template <int Dim>
SpinDown gaussian_vortex(double core_in_dx, int steps, double& relative_error) {
  const double dx = 2.5e-4, core = core_in_dx * dx;
  const double omega = 0.1 / (core * std::sqrt(0.5) * std::exp(-0.5));  // peak speed 0.1 m/s
  auto sim = spinning_drop<Dim>(3.0 * core_in_dx, omega, core);
  const SpinDown r = spin_down(sim, steps);
  const double nu = sim.params().viscosity / sim.params().rest_density;
  const double theory = vortex_viscous_work(Dim, r.energy0, nu, r.time, core);
  relative_error = r.viscous_work / theory - 1.0;
  std::printf("%dD Gaussian vortex, core %.0f dx, %zu particles, %d steps: W_v / KE0 %.4f, theory "
              "%.4f (%+.2f %%), kinetic + compression - W_v drift %.2e of KE0\n",
              Dim, core_in_dx, sim.particles().owned, steps, r.viscous_work / r.energy0,
              theory / r.energy0, 100.0 * relative_error, r.drift());
  return r;
}

// Against the theory: W_v over 300 steps (0.94 ms), in which the vortex loses a third (2D) or
// two thirds (3D) of its energy, and the kinetic plus compression energy that W_v must account
// for. And the first 10 steps' rate at two resolutions: the discrete dissipation falls short of
// the continuum's by an error of second order in dx / core, as the kernel's smoothing is.
// Measured, 2D (core 5 dx): W_v -3.84 % from the theory over 300 steps, drift -1.1e-7 of KE0
// against W_v = -0.336 KE0; 10 steps -6.35 % (5 dx), -2.76 % (7 dx), a ratio 0.43 for the
// second order's (5/7)^2 = 0.51. 3D (core 3 dx): -6.0 %, drift -1.25e-6 against W_v =
// -0.678 KE0; 10 steps -19.3 % (3 dx), -10.9 % (4 dx), a ratio 0.57 for (3/4)^2 = 0.56. The
// drift is the integrator's: a quarter of it at half the step, with W_v the same to 2e-5.
template <int Dim>
void expect_gaussian_vortex_decay(double coarse, double fine, double tolerance,
                                  double drift_tolerance) {
  double error = 0.0, early_coarse = 0.0, early_fine = 0.0;
  const SpinDown r = gaussian_vortex<Dim>(coarse, 300, error);
  gaussian_vortex<Dim>(coarse, 10, early_coarse);
  gaussian_vortex<Dim>(fine, 10, early_fine);
  EXPECT_LT(std::abs(error), tolerance);
  EXPECT_LT(std::abs(r.drift()), drift_tolerance);
  EXPECT_LT(r.viscous_work, -0.3 * r.energy0);  // a run that would not balance without W_v
  const double second_order = (coarse / fine) * (coarse / fine);
  EXPECT_LT(early_coarse, 0.0);
  EXPECT_LT(early_fine, 0.0);
  EXPECT_GT(early_fine / early_coarse, 0.7 * second_order);
  EXPECT_LT(early_fine / early_coarse, 1.2 * second_order);
}

TEST(EnergyBudget, ViscousWorkIsTheDecayOfAGaussianVortex2d) {
  expect_gaussian_vortex_decay<2>(5.0, 7.0, 0.05, 3e-7);
}
TEST(EnergyBudget, ViscousWorkIsTheDecayOfAGaussianVortex3d) {
  expect_gaussian_vortex_decay<3>(3.0, 4.0, 0.075, 3e-6);
}

// An elliptic viscous drop with surface tension (aspect 1.5, mu = 0.05 Pa s, the program's
// method without its density diffusion, a term outside the exchange), 300 steps (0.94 ms) from
// rest as it starts to round. The pair terms of Eq 3 and the continuity density exchange
// kinetic and compression energy exactly, and shifting moves no velocity or density, so the
// scheme conserves kinetic + compression - surface_work - viscous_work, to the integrator's error:
// measured 2.1e-4 of the surface work (2.3e-5 at half the step, the same without shifting),
// where W_v is 8.0 % of it. The full balance, total_energy - viscous_work, holds only as far as
// the surface force's work is the fall of the measured surface energy: it is off by 28 % of the
// surface work (the force does 1.25e-3 J/m for 0.90e-3 J/m released), which is the surface
// force's own budget (the tests above), not asserted here.
TEST(EnergyBudget, ViscousDropWithSurfaceTensionKeepsItsMechanicalBudget2d) {
  Case c = surface_drop_case(2, 2e-3, 2.5e-4, 1.5);
  c.fluid.viscosity = 0.05;
  c.discretization.density_diffusion = 0.0;
  Simulation<2> sim(c, fill_bodies<2>(c));
  const auto d0 = sim.diagnostics();
  for (int k = 0; k < 300; ++k) sim.step();
  const auto d = sim.diagnostics();
  const double mechanical = (d.kinetic_energy + d.compression_energy) -
                            (d0.kinetic_energy + d0.compression_energy) - d.surface_work -
                            d.viscous_work;
  const double total = d.total_energy - d0.total_energy - d.viscous_work;
  std::printf("2D viscous ellipse, %zu particles, to %.3g ms: kinetic %.4e, compression %.4e, "
              "surface work %.4e, viscous work %.4e J/m; mechanical budget off by %.2e of the "
              "surface work, total_energy - viscous_work by %.2e; surface energy %.5e -> %.5e\n",
              sim.particles().owned, 1e3 * d.time, d.kinetic_energy, d.compression_energy,
              d.surface_work, d.viscous_work, mechanical / d.surface_work, total / d.surface_work,
              d0.surface_energy, d.surface_energy);
  EXPECT_EQ(d.total_energy, d.kinetic_energy + d.compression_energy + d.surface_energy);
  EXPECT_LT(d.viscous_work, -0.05 * d.surface_work);
  EXPECT_LT(std::abs(mechanical), 5e-4 * d.surface_work);
}

// viscous_work sums per-particle powers in fixed blocks (ordered_sum): the same bits at any
// thread count. 5024 particles, two blocks of 4096.
TEST(EnergyBudget, ViscousWorkDoesNotDependOnTheThreadCount) {
  const auto work = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    auto sim = spinning_drop<2>(40.0, 100.0, 2.5e-3);
    for (int k = 0; k < 20; ++k) sim.step();
    omp_set_num_threads(saved);
    EXPECT_GT(sim.particles().owned, 4096u);
    return sim.diagnostics().viscous_work;
  };
  const double one = work(1);
  const double two = work(2);
  EXPECT_LT(one, 0.0);
  EXPECT_EQ(one, two);
}

}  // namespace
}  // namespace meniscus
