// Conservation properties of the scheme without surface tension: linear momentum (pair forces
// cancel), angular momentum (central pressure forces), energy (no source without surface
// tension), and independence of the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <functional>
#include <random>

#include "meniscus/setup/rest_masses.hpp"
#include "meniscus/sim/simulation.hpp"
#include "test_support.hpp"

namespace meniscus {
namespace {

// Rigid rotation at `omega` plus a uniform drift.
template <int Dim>
void set_motion(ParticleStore<Dim>& s, double omega, const Vec<Dim>& drift) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    Vec<Dim> v = drift;
    v[0] += -omega * s.position[i][1];
    v[1] += omega * s.position[i][0];
    s.velocity[i] = v;
  }
}

template <int Dim>
void add_noise(ParticleStore<Dim>& s, double amplitude, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& v : s.velocity)
    for (int d = 0; d < Dim; ++d) v[d] += u(rng);
}

template <int Dim>
Simulation<Dim> make_drop(Case c, double radius_in_dx, double omega, const Vec<Dim>& drift,
                          double noise) {
  // A rest state (zero pressure everywhere) with plain summation density: the scheme is then
  // variational, so what the tests see is the integrator's and the dissipation's doing.
  auto store = testing::lattice_drop<Dim>(c.discretization.spacing, radius_in_dx, c.fluid.density, 0.0);
  const auto rest = set_rest_masses(store, c.smoothing_length(), c.fluid.density);
  EXPECT_LT(rest.max_density_error, 1e-9);
  set_motion(store, omega, drift);
  if (noise > 0.0) add_noise(store, noise, 11);
  return Simulation<Dim>(c, std::move(store));
}

template <int Dim>
void expect_linear_momentum_conserved() {
  Case c = testing::water_case(Dim);
  c.fluid.viscosity = 0.05;  // strong viscosity, so the viscous pair terms matter
  Vec<Dim> drift = Vec<Dim>::Zero();
  drift[0] = 0.3;
  drift[1] = -0.2;
  auto sim = make_drop<Dim>(c, Dim == 2 ? 10.0 : 5.0, 40.0, drift, 0.05);
  const auto start = sim.diagnostics();
  std::vector<double> mass_by_id(sim.particles().size());
  for (std::size_t i = 0; i < mass_by_id.size(); ++i) mass_by_id[sim.particles().id[i]] = sim.particles().mass[i];
  for (int k = 0; k < 1000; ++k) sim.step();
  const auto end = sim.diagnostics();
  // Every particle keeps its mass exactly (reordering moves it, nothing changes it).
  for (std::size_t i = 0; i < mass_by_id.size(); ++i) ASSERT_EQ(sim.particles().mass[i], mass_by_id[sim.particles().id[i]]);
  const double scale = start.mass * 0.3;
  const double error = (end.momentum - start.momentum).norm() / scale;
  std::printf("%dD momentum relative change over 1000 steps: %.2e\n", Dim, error);
  EXPECT_LT(error, 1e-13);
  EXPECT_NEAR(end.mass, start.mass, 1e-14 * start.mass);  // the same masses summed in another order
}

// A drop fired at c / 2: the predictor moves particles past the skin, the lists are rebuilt for
// the predicted state, and the pair forces still cancel.
TEST(Conservation, FastDropRebuildsListsAndKeepsMomentum) {
  Case c = testing::water_case(2);
  Vec<2> drift(10.0, -3.0);
  auto sim = make_drop<2>(c, 8.0, 0.0, drift, 0.5);
  const auto start = sim.diagnostics();
  for (int k = 0; k < 50; ++k) sim.step();
  const auto end = sim.diagnostics();
  EXPECT_EQ(sim.skin_rebuilds(), 50);
  EXPECT_LT((end.momentum - start.momentum).norm() / (start.mass * drift.norm()), 1e-14);
}

TEST(Conservation, LinearMomentumToRoundOff2D) { expect_linear_momentum_conserved<2>(); }
TEST(Conservation, LinearMomentumToRoundOff3D) { expect_linear_momentum_conserved<3>(); }

template <int Dim>
double angular_momentum_drift(const std::function<void(Case&)>& setup, int steps) {
  Case c = testing::water_case(Dim);
  setup(c);
  // Rim speed 0.5 m/s: well below c, so the drop stays near its rest density.
  const double radius_in_dx = Dim == 2 ? 10.0 : 5.0;
  const double omega = 0.5 / (radius_in_dx * c.discretization.spacing);
  auto sim = make_drop<Dim>(c, radius_in_dx, omega, Vec<Dim>::Zero(), 0.0);
  const auto start = sim.diagnostics();
  for (int k = 0; k < steps; ++k) sim.step();
  const auto end = sim.diagnostics();
  return (end.angular_momentum - start.angular_momentum).norm() / start.angular_momentum.norm();
}

std::function<void(Case&)> viscous(double viscosity, double xsph) {
  return [=](Case& c) {
    c.fluid.viscosity = viscosity;
    c.discretization.xsph_epsilon = xsph;
  };
}

TEST(Conservation, AngularMomentumInviscid2D) {
  const double drift = angular_momentum_drift<2>(viscous(0.0, 0.0), 1000);
  std::printf("2D angular momentum drift, mu = 0, eps = 0, 1000 steps: %.2e\n", drift);
  EXPECT_LT(drift, 1e-6);
}
TEST(Conservation, AngularMomentumInviscid3D) {
  const double drift = angular_momentum_drift<3>(viscous(0.0, 0.0), 1000);
  std::printf("3D angular momentum drift, mu = 0, eps = 0, 1000 steps: %.2e\n", drift);
  EXPECT_LT(drift, 1e-6);
}
// Viscosity and XSPH are not central, so angular momentum drifts: measured and reported, with
// a bound that catches a broken sign or a missing term (rigid rotation has no shear).
TEST(Conservation, AngularMomentumWithViscosityAndXsphReported) {
  const double d2 = angular_momentum_drift<2>(viscous(1e-3, 0.5), 1000);
  const double d3 = angular_momentum_drift<3>(viscous(1e-3, 0.5), 1000);
  std::printf("angular momentum drift, mu = 1e-3, eps = 0.5, 1000 steps: 2D %.2e, 3D %.2e\n", d2, d3);
  EXPECT_LT(d2, 1e-2);
  EXPECT_LT(d3, 1e-2);
}

// The corrected viscous term's pair forces are not central; remove_viscous_torque takes their
// net torque out of each piece, so a spinning drop with shear in it (velocity noise) keeps its
// angular momentum to round-off (measured 7.5e-16 in 2D and 7.3e-16 in 3D in 300 steps at
// mu = 1e-2); without that removal it drifts by 9.6e-6 (2D) and 1.4e-4 (3D), with the plain
// gradient, which has none, by 1.4e-4 and 1.2e-3.
template <int Dim>
double sheared_spin_drift(bool corrected) {
  Case c = testing::water_case(Dim);
  c.fluid.viscosity = 1e-2;
  c.discretization.xsph_epsilon = 0.0;
  c.discretization.viscous_gradient = corrected ? "corrected" : "plain";
  const double radius_in_dx = Dim == 2 ? 10.0 : 5.0;
  const double omega = 0.5 / (radius_in_dx * c.discretization.spacing);
  auto sim = make_drop<Dim>(c, radius_in_dx, omega, Vec<Dim>::Zero(), 0.05);
  const auto start = sim.diagnostics();
  for (int k = 0; k < 300; ++k) sim.step();
  const auto end = sim.diagnostics();
  return (end.angular_momentum - start.angular_momentum).norm() / start.angular_momentum.norm();
}

TEST(Conservation, CorrectedViscousTermKeepsAngularMomentum) {
  const double d2 = sheared_spin_drift<2>(true), d3 = sheared_spin_drift<3>(true);
  const double p2 = sheared_spin_drift<2>(false), p3 = sheared_spin_drift<3>(false);
  std::printf("angular momentum drift, mu = 1e-2, sheared spin, 300 steps: corrected 2D %.2e, "
              "3D %.2e; plain (no torque removal) 2D %.2e, 3D %.2e\n", d2, d3, p2, p3);
  EXPECT_LT(d2, 1e-8);
  EXPECT_LT(d3, 1e-8);
}

// Shifting moves particles without their velocities and so changes the angular momentum; with
// its correction the spinning drop keeps it as well as with no shifting at all.
TEST(Conservation, ShiftingKeepsAngularMomentumWithItsCorrection) {
  for (const int dim : {2, 3}) {
    const auto drift = [&](double a, const char* correction) {
      // Detection on (no surface tension), so that the shift is tangential at the surface as
      // in the cases that use it; no viscosity, no XSPH.
      const auto setup = [&](Case& c) {
        c.fluid.viscosity = 0.0;
        c.discretization.xsph_epsilon = 0.0;
        c.surface.model = "zhang2010";
        c.discretization.shifting = a;
        c.discretization.shifting_correction = correction;
      };
      return dim == 2 ? angular_momentum_drift<2>(setup, 200) : angular_momentum_drift<3>(setup, 200);
    };
    const double plain = drift(0.01, "none");
    const double corrected = drift(0.01, "per_piece_angular");
    std::printf("%dD angular momentum drift over 200 steps: shifting 0.01 %.2e, with its "
                "correction %.2e\n", dim, plain, corrected);
    EXPECT_GT(plain, 1e-5);
    EXPECT_LT(corrected, 1e-12);  // round-off: the pressure forces are central (tests above)
  }
}

// Without surface tension there is no energy source. From a rest state (compression energy
// zero), kinetic plus compression energy E must not grow with viscosity, so the kinetic energy
// never exceeds E(0) = KE(0). XSPH (Eq 4) moves particles with a smoothed velocity that the momentum
// equation does not see, so it is not energy-conservative: with it on, the growth is measured,
// reported and bounded.
struct EnergyHistory {
  double max_energy_ratio = 0.0;   // max over steps of E / E_0
  double max_kinetic_ratio = 0.0;  // max over steps of KE / E_0
  double final_ratio = 0.0;        // E_end / E_0
};

template <int Dim>
EnergyHistory energy_history(double omega, double noise, double viscosity, double xsph,
                             double cfl = 0.25) {
  Case c = testing::water_case(Dim);
  c.time.cfl = cfl;
  c.fluid.viscosity = viscosity;
  c.discretization.xsph_epsilon = xsph;
  auto sim = make_drop<Dim>(c, Dim == 2 ? 10.0 : 5.0, omega, Vec<Dim>::Zero(), noise);
  auto d = sim.diagnostics();
  const double e0 = d.kinetic_energy + d.compression_energy;
  double previous = e0;
  EnergyHistory h;
  const int steps = static_cast<int>(1000 * 0.25 / cfl);  // the same simulated time at any cfl
  for (int k = 0; k < steps; ++k) {
    sim.step();
    d = sim.diagnostics();
    const double e = d.kinetic_energy + d.compression_energy;
    h.max_energy_ratio = std::max(h.max_energy_ratio, e / e0);
    h.max_kinetic_ratio = std::max(h.max_kinetic_ratio, d.kinetic_energy / e0);
    previous = e;
  }
  h.final_ratio = previous / e0;
  std::printf("%dD omega %.0f noise %.2f mu %.0e eps %.1f: max E/E0 %.6f, max KE/E0 %.6f, "
              "E_end/E0 %.6f\n", Dim, omega, noise, viscosity, xsph, h.max_energy_ratio,
              h.max_kinetic_ratio, h.final_ratio);
  return h;
}

template <int Dim>
void expect_energy_never_grows(double omega, double noise) {
  const auto h = energy_history<Dim>(omega, noise, 1e-3, 0.0);
  // The predictor-corrector is not symplectic: E may rise above E0 by the integrator's error
  // (measured 4e-5 at most at cfl 0.25; see EnergyExcessIsTheIntegrators for its dt^2 scaling).
  EXPECT_LE(h.max_energy_ratio, 1.0 + 1e-4);
  EXPECT_LE(h.max_kinetic_ratio, 1.0 + 1e-6);
  EXPECT_LT(h.final_ratio, 1.0);
}

TEST(Conservation, EnergyNeverGrowsSpinning2D) { expect_energy_never_grows<2>(2000.0, 0.0); }
TEST(Conservation, EnergyNeverGrowsSpinning3D) { expect_energy_never_grows<3>(2000.0, 0.0); }
TEST(Conservation, EnergyNeverGrowsStirred2D) { expect_energy_never_grows<2>(0.0, 0.1); }
TEST(Conservation, EnergyNeverGrowsStirred3D) { expect_energy_never_grows<3>(0.0, 0.1); }

// What energy E rises above E0 shrinks with dt like the integrator's error, order 2.
TEST(Conservation, EnergyExcessIsTheIntegrators) {
  const double coarse = energy_history<2>(2000.0, 0.0, 0.0, 0.0, 0.25).max_energy_ratio - 1.0;
  const double fine = energy_history<2>(2000.0, 0.0, 0.0, 0.0, 0.125).max_energy_ratio - 1.0;
  std::printf("energy excess: cfl 0.25 %.2e, cfl 0.125 %.2e, ratio %.2f\n", coarse, fine, coarse / fine);
  EXPECT_GT(coarse / fine, 3.0);
}

TEST(Conservation, EnergyGrowthWithXsphReported) {
  const auto spin = energy_history<2>(2000.0, 0.0, 1e-3, 0.5);
  const auto stir = energy_history<2>(0.0, 0.1, 1e-3, 0.5);
  // Measured: E peaks 2.6 % above E0 for the spinning drop over 1000 steps; 5 % catches a sign error.
  EXPECT_LT(spin.max_energy_ratio, 1.05);
  EXPECT_LT(spin.final_ratio, 1.05);
  EXPECT_LT(stir.final_ratio, 1.05);
}

template <int Dim>
ParticleStore<Dim> run_with_threads(int threads, int steps, const char* surface_model) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Case c = testing::water_case(Dim);
  c.surface.model = surface_model;
  c.discretization.reorder_every = 10;
  auto sim = make_drop<Dim>(c, Dim == 2 ? 12.0 : 6.0, 500.0, Vec<Dim>::Zero(), 0.05);
  for (int k = 0; k < steps; ++k) sim.step();
  omp_set_num_threads(saved);
  return sim.particles();
}

template <int Dim>
void expect_thread_count_independent(const char* surface_model) {
  const auto one = run_with_threads<Dim>(1, 100, surface_model);
  const auto two = run_with_threads<Dim>(2, 100, surface_model);
  ASSERT_EQ(one.size(), two.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one.id[i], two.id[i]);
    worst = std::max(worst, (one.position[i] - two.position[i]).norm() / one.position[i].norm());
    worst = std::max(worst, (one.velocity[i] - two.velocity[i]).norm() / (one.velocity[i].norm() + 1e-30));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Conservation, ThreadCountIndependent2D) { expect_thread_count_independent<2>("none"); }
TEST(Conservation, ThreadCountIndependent3D) { expect_thread_count_independent<3>("none"); }
// With detection, Eq 2's fixed point and reconstruction in every evaluation.
TEST(Conservation, ThreadCountIndependentWithSurface2D) { expect_thread_count_independent<2>("zhang2010"); }
TEST(Conservation, ThreadCountIndependentWithSurface3D) { expect_thread_count_independent<3>("zhang2010"); }

}  // namespace
}  // namespace meniscus
