// The relaxation before the run (relax.hpp, `[relax] capillary_times`), as every drop has it:
// a packed ellipse is relaxed in its equal-area circle for a given number of capillary times and
// stretched back onto the ellipse, keeping its particles, masses and rest, and moving them by a
// fraction of a spacing; with no time, no surface tension or a lattice fill it leaves the fill
// alone.
#include "meniscus/sim/relax.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/diagnostics.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

Case drop_case_file(double capillary_times) {
  Case c = testing::read_shipped_case("oscillating_drop_2d.toml");
  c.relax.capillary_times = capillary_times;
  return c;
}

// moment_xx / moment_yy about the centroid (as diagnostics.csv has them): a_x^2 / a_y^2 for a
// uniform ellipse.
double moment_ratio(const ParticleStore<2>& p, const Case& c) {
  DiagnosticsCalculator<2> diagnostics;
  const Vec<2> m = diagnostics.compute(p, c.fluid.density, c.fluid.sound_speed).moment;
  return m.x() / m.y();
}

TEST(Relaxation, RelaxesThePackedEllipseInItsCircleAndStretchesItBack) {
  const Case c = drop_case_file(0.125);
  EXPECT_TRUE(relaxes_body(c, 0));
  // An eighth of the capillary time sqrt(rho R^3 / sigma), R = sqrt(a b) the equal-area radius,
  // at the acoustic step: 0.632 ms of 3.125 us, 203 steps.
  const double acoustic_step = c.time.cfl * c.smoothing_length() / c.fluid.sound_speed;
  const double radius = std::sqrt(c.bodies[0].semi_axes[0] * c.bodies[0].semi_axes[1]);
  const double capillary_time =
      std::sqrt(c.fluid.density * std::pow(radius, 3) / c.fluid.surface_tension);
  const long steps = static_cast<long>(std::ceil(0.125 * capillary_time / acoustic_step));
  EXPECT_EQ(steps, 203);
  EXPECT_EQ(relaxation_steps(c), steps);
  const ParticleStore<2> packed = fill_bodies<2>(c);
  ParticleStore<2> relaxed = packed;
  const RelaxReport r = relax_bodies<2>(c, relaxed);
  ASSERT_TRUE(r.ran);
  // In an eighth of a capillary time the damped drop does not come down to the tolerance, a
  // hundredth of the capillary speed sqrt(sigma / (rho R)) (7.9 mm/s), so all the steps run.
  EXPECT_EQ(r.steps, steps);
  EXPECT_NEAR(relaxation_speed_tolerance(c),
              0.01 * std::sqrt(c.fluid.surface_tension / (c.fluid.density * radius)), 1e-15);
  EXPECT_GT(r.final_max_speed, relaxation_speed_tolerance(c));
  EXPECT_EQ(r.tolerance, relaxation_speed_tolerance(c));
  EXPECT_FALSE(r.at_rest);  // the run is told it starts from a drop still settling
  EXPECT_NEAR(r.simulated_time / (steps * acoustic_step), 1.0, 1e-3);

  ASSERT_EQ(relaxed.owned, packed.owned);
  const double dx = c.discretization.spacing;
  double largest_move = 0.0;
  for (std::size_t i = 0; i < packed.owned; ++i) {
    EXPECT_EQ(relaxed.mass[i], packed.mass[i]);
    EXPECT_EQ(relaxed.velocity[i], packed.velocity[i]);  // at rest, as filled
    largest_move = std::max(largest_move, (relaxed.position[i] - packed.position[i]).norm());
  }
  EXPECT_GT(largest_move, 1e-4 * dx);
  EXPECT_LT(largest_move, 0.5 * dx);
  // Back on the ellipse: the second moments' ratio is the semi-axes' squared, 1.1^2, for the
  // packing within its discreteness (measured 0.9922 of it at 810 particles), and the relaxed
  // drop is no further from it (measured 0.9967; the circle would be 1 / 1.21 of it).
  const double ellipse = std::pow(c.bodies[0].semi_axes[0] / c.bodies[0].semi_axes[1], 2);
  const double packed_off = std::abs(moment_ratio(packed, c) / ellipse - 1.0);
  const double relaxed_off = std::abs(moment_ratio(relaxed, c) / ellipse - 1.0);
  std::printf("moment ratio / the ellipse's: packed %.4f, relaxed %.4f\n",
              moment_ratio(packed, c) / ellipse, moment_ratio(relaxed, c) / ellipse);
  EXPECT_LT(packed_off, 1e-2);
  EXPECT_LE(relaxed_off, packed_off);
  // The continuity density keeps the relaxed densities, which differ from the uniform start.
  const auto [lo, hi] =
      std::minmax_element(relaxed.density.begin(), relaxed.density.begin() + relaxed.owned);
  EXPECT_DOUBLE_EQ(*lo, r.min_density);
  EXPECT_DOUBLE_EQ(*hi, r.max_density);
  EXPECT_GT(*hi - *lo, 0.0);
}

TEST(Relaxation, AFillAtRestIsNotTakenForADropAtRest) {
  // At sigma = 0.5 the drop's first steps are slower than the tolerance (a hundredth of its
  // capillary speed, 3.5 mm/s) only because the fill starts at rest: the damped velocities take
  // ln 20 / -ln(1 - 0.02) = 148.3 steps to reach 95 % of the speed the forces drive them to.
  // Judged earlier, the relaxation stopped after 12 steps, having moved nothing.
  Case c = drop_case_file(0.1);
  c.fluid.surface_tension = 0.5;
  ParticleStore<2> p = fill_bodies<2>(c);
  const RelaxReport r = relax_bodies<2>(c, p);
  ASSERT_TRUE(r.ran);
  EXPECT_LT(r.initial_max_speed, r.tolerance);
  EXPECT_GE(r.steps, 149);
  EXPECT_TRUE(r.at_rest ? r.final_max_speed < r.tolerance : r.steps == relaxation_steps(c));
}

TEST(Relaxation, LeavesTheFillAloneWithoutTimeTensionOrACurvedNonLatticeBody) {
  for (int variant = 0; variant < 3; ++variant) {
    Case c = drop_case_file(0.125);
    if (variant == 0) c.relax.capillary_times = 0.0;
    if (variant == 1) c.fluid.surface_tension = 0.0;
    if (variant == 2) c.bodies[0].fill = "lattice";
    EXPECT_FALSE(relaxes_body(c, 0)) << "variant " << variant;
    const ParticleStore<2> filled = fill_bodies<2>(c);
    ParticleStore<2> after = filled;
    EXPECT_FALSE(relax_bodies<2>(c, after).ran) << "variant " << variant;
    for (std::size_t i = 0; i < filled.owned; ++i) {
      ASSERT_EQ(after.position[i], filled.position[i]) << "variant " << variant;
      ASSERT_EQ(after.density[i], filled.density[i]) << "variant " << variant;
    }
  }
  // A square is no equilibrium shape to relax in, whatever its fill.
  Case square = drop_case_file(0.125);
  square.bodies[0].shape = "rectangle";
  square.bodies[0].size = {8e-3, 8e-3};
  EXPECT_FALSE(relaxes_body(square, 0));
}

}  // namespace
}  // namespace meniscus
