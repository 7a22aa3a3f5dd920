// Drops under surface tension in the default suite, reduced from the paper's benchmarks so they
// run in a few minutes: the static Laplace pressure in 2D and 3D, the mode-2 frequency of a
// reduced 3D drop (within 5 %), of a 2D drop at R = 32 dx started with a mode-2 velocity from
// the round drop (within 3 %), and of the paper's 798-particle drop as its case file runs it,
// one period (within 3 %), with detection once per step or at every evaluation (the same
// omega within 0.1 %); and the cube's case file at twice its spacing, which must stay whole
// and settle. The paper's 3224-particle target, which the method does not meet (its sweep in
// docs/validation/dynamics.md: up to 1.36 % against the paper's 0.43 %), is a
// "validation"-label test in tests/validation/.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "drop_dynamics_support.hpp"

namespace meniscus {
namespace {

using testing::expect_laplace_pressure;
using testing::measure_mode_two;
using testing::read_shipped_case;
using testing::surface_drop_case;

TEST(DropDynamics, StaticDropHoldsTheLaplacePressure2d) {
  // R = 16 dx, 812 particles, 2 ms. Measured +3.68 % of sigma / R (the target of the
  // one-method issue is 2 %, this bound 5 %), largest speed 0.513 of the capillary speed: the
  // relaxation ends at its cap before the outer layers have settled (docs/method.md).
  expect_laplace_pressure<2>(4.0e-3, 2.5e-4, 2.0e-3);
}

TEST(DropDynamics, StaticDropHoldsTheLaplacePressure3d) {
  // R = 12 dx, about 7200 particles, 0.6 ms (two acoustic crossings of the drop). Measured
  // -2.05 % of 2 sigma / R, largest speed 0.091 of the capillary speed.
  expect_laplace_pressure<3>(3.0e-3, 2.5e-4, 6.0e-4);
}

TEST(DropDynamics, ModeTwoFrequencyReducedDrop3d) {
  // R = 3.42 mm at dx = 0.5 mm (about 1280 particles), aspect ratio 1.1, 1.3 periods.
  // Measured -2.49 % against Rayleigh (689.49 against 707.08 rad/s), damping 41.4 1/s against
  // the exact viscous drop's 0.423.
  const Case c = surface_drop_case(3, 3.42e-3, 5.0e-4, 1.1);
  const auto m = measure_mode_two<3>(c, 0.0115);
  EXPECT_NEAR(m.rel_error, 0.0, 0.05);
}

TEST(DropDynamics, ModeTwoFrequencyAtThirtyTwoSpacings2d) {
  // R = 4 mm at dx = 0.125 mm (3228 particles), started round with the strain rate that gives
  // about the paper's amplitude (0.2 mm), run 14 ms (about one period). Measured +0.59 %
  // against Rayleigh (486.97 against 484.13 rad/s).
  Case c = surface_drop_case(2, 4.0e-3, 1.25e-4, 1.0, 24.2);
  const auto m = measure_mode_two<2>(c, 0.014);
  EXPECT_NEAR(m.rel_error, 0.0, 0.03);
}

TEST(DropDynamics, PaperOscillatingDrop798OnePeriodWithinThreePercent) {
  // The paper's coarsest 2D drop as cases/oscillating_drop_2d.toml runs it (810 particles,
  // aspect ratio 1.1, sigma = 2.5), one period of 13.0 ms. Measured +1.57 % against Rayleigh
  // (491.72 against 484.14 rad/s; the report's 30 ms run of the same case has this period at
  // +1.58 %).
  const auto m = testing::measure_case_file_mode_two<2>("oscillating_drop_2d.toml", 0.0135);
  EXPECT_NEAR(m.rel_error, 0.0, 0.03);
}

TEST(DropDynamics, ViscousDropDampsAsTheExactTheory2d) {
  // cases/oscillating_drop_2d.toml (R/dx = 16) at Ohnesorge numbers 0.01 and 0.1, 30 ms: the
  // damping and the frequency against the exact linear theory of the viscous drop (theory.hpp),
  // not Lamb's limit, which is 5 % and 21 % above it here. The targets are 15 % on the damping
  // and 1 % on omega. Measured with the program's method: at Oh = 0.01 omega +0.89 % from the
  // exact (488.02 against 483.73 rad/s) and the damping 1.82 of it (13.7 against 7.54 1/s),
  // which is NOT the target (the numerical part of the damping, docs/method.md); at Oh = 0.1
  // the damping 1.01 of the exact (65.9 against 65.19 1/s) and omega +1.40 % from it (478.11
  // against 471.50), NOT the target either. The bounds below hold the method where it stands
  // so that a change that makes it worse fails.
  const double mu_per_oh = std::sqrt(1000.0 * 2.5 * 4.0e-3);
  struct Bound {
    double oh, damping_low, damping_high, omega;
  };
  for (const Bound b : {Bound{0.01, 1.0, 2.1, 0.01}, Bound{0.1, 0.85, 1.15, 0.025}}) {
    const auto m = testing::measure_case_file_mode_two<2>(
        "oscillating_drop_2d.toml", 0.03, {fmt::format("fluid.viscosity={}", b.oh * mu_per_oh)});
    EXPECT_GT(m.fit.gamma / m.exact.gamma, b.damping_low) << "Oh = " << b.oh;
    EXPECT_LT(m.fit.gamma / m.exact.gamma, b.damping_high) << "Oh = " << b.oh;
    EXPECT_NEAR(m.fit.omega / m.exact.omega, 1.0, b.omega) << "Oh = " << b.oh;
  }
}

TEST(DropDynamics, DetectionOncePerStepKeepsTheFrequencyOfDetectionPerEvaluation2d) {
  // The 798-particle drop's period both ways: [surface] detection = "per_step" (the method's)
  // runs half the coverage tests and must not move omega by more than 0.1 % (measured 491.72
  // rad/s both ways, the damping 5.06 and 5.04 1/s).
  Case c = read_shipped_case("oscillating_drop_2d.toml");
  c.surface.detection = "per_step";
  const auto once = measure_mode_two<2>(c, 0.0135);
  c.surface.detection = "per_evaluation";
  const auto twice = measure_mode_two<2>(c, 0.0135);
  EXPECT_EQ(once.detections, once.steps + 1);  // the initial state, then once per step
  EXPECT_EQ(twice.detections, 2 * twice.steps + 1);
  EXPECT_NEAR(once.fit.omega / twice.fit.omega, 1.0, 1e-3);
}

TEST(DropDynamics, ReducedCubeFromItsCaseFileStaysWholeAndSettles) {
  // cases/cube_drop_3d.toml at twice its spacing (12^3 = 1728 particles, side 6 mm), 4 ms:
  // more than the linear n = 4 period (3.4 ms at this size; the large first swing is slower,
  // its kinetic energy peaking at 0.6 ms and again near 2.9 ms). Measured: largest speed
  // 2.16 m/s, last / first third kinetic-energy peak 0.618, volume drift 0.052 %, no particle
  // off.
  Case c = read_shipped_case("cube_drop_3d.toml");
  c.discretization.spacing = 5.0e-4;
  c.bodies[0].size = {6.0e-3, 6.0e-3, 6.0e-3};
  const double end = 4.0e-3;
  Simulation<3> sim(c, fill_bodies<3>(c));
  ASSERT_EQ(sim.particles().owned, 1728u);
  double early_peak = 0.0, late_peak = 0.0, max_speed = 0.0, volume0 = 0.0, volume_drift = 0.0;
  while (sim.time() < end * (1.0 - 1e-12)) {
    const auto d = sim.diagnostics();
    if (volume0 == 0.0) volume0 = d.volume;
    volume_drift = std::max(volume_drift, std::abs(d.volume / volume0 - 1.0));
    max_speed = std::max(max_speed, d.max_speed);
    // The peaks over the first and last thirds, as validate-paper's envelope_ratio.
    if (d.time < end / 3.0) early_peak = std::max(early_peak, d.kinetic_energy);
    if (d.time > 2.0 * end / 3.0) late_peak = std::max(late_peak, d.kinetic_energy);
    sim.step(end);
  }
  const FlyingParticles off = testing::flying_particles(sim, c.discretization.spacing);
  std::printf(
      "reduced cube, 1728 particles: largest speed %.3g m/s, kinetic energy peaks %.3g "
      "(first third) and %.3g J (last third), ratio %.3f; volume drift %.3g; %zu "
      "particles off\n",
      max_speed, early_peak, late_peak, late_peak / early_peak, volume_drift, off.flying);
  EXPECT_EQ(off.flying, 0u);
  EXPECT_LT(max_speed, 3.0);  // the paper's largest is 1.22 m/s (full cube, 0.5 ms)
  // The n = 4 mode hands its energy back and forth with the surface; decaying means the late
  // peak stays well below the first.
  EXPECT_LT(late_peak, 0.7 * early_peak);
  EXPECT_LT(volume_drift, 0.01);
}

TEST(DropDynamics, ReducedCubeKeepsTheSymmetryOfItsAxes) {
  // The cube's lattice is the same under any swap of the axes, so its second moments and
  // extents must stay equal along x, y and z but for round-off. Where a surface neighbour's
  // normal is exactly perpendicular (a face against the next face of an edge), a 3D fit whose
  // face tests went either way by round-off would break it (4.4e-5 apart after 20 steps).
  // Measured: moments 4.7e-15 apart, extents equal.
  Case c = read_shipped_case("cube_drop_3d.toml");
  c.discretization.spacing = 5.0e-4;
  c.bodies[0].size = {6.0e-3, 6.0e-3, 6.0e-3};
  Simulation<3> sim(c, fill_bodies<3>(c));
  double worst_moment = 0.0, worst_extent = 0.0;
  for (int step = 0; step < 20; ++step) {
    sim.step(c.time.end);
    const auto d = sim.diagnostics();
    worst_moment =
        std::max(worst_moment, (d.moment.maxCoeff() - d.moment.minCoeff()) / d.moment.maxCoeff());
    worst_extent =
        std::max(worst_extent, (d.extent.maxCoeff() - d.extent.minCoeff()) / d.extent.maxCoeff());
  }
  std::printf("reduced cube, 20 steps: moments %.3g and extents %.3g apart\n", worst_moment,
              worst_extent);
  EXPECT_LT(worst_moment, 1e-11);
  EXPECT_LT(worst_extent, 1e-11);
}

}  // namespace
}  // namespace meniscus

namespace meniscus {
namespace {

TEST(DropDynamics, ARunawayParticleStopsTheRunWithStepTimeAndParticle) {
  // A drop thrown faster than the sound speed: the weakly compressible model does not hold, and
  // the check that catches exploding runs stops it before the first step.
  Case c = surface_drop_case(2, 1.0e-3, 2.5e-4);
  c.bodies[0].velocity = {25.0, 0.0};  // c = 20 m/s
  try {
    Simulation<2> sim(c, fill_bodies<2>(c));
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 0"), std::string::npos) << m;
    EXPECT_NE(m.find("time 0 s"), std::string::npos) << m;
    EXPECT_TRUE(std::regex_search(m, std::regex("particle [0-9]+ has"))) << m;
    EXPECT_NE(m.find("above the sound speed"), std::string::npos) << m;
    EXPECT_NE(m.find("speed 25 m/s"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace meniscus
