// The relaxation before the run (relax.hpp, `[relax] steps`), as the 2D drop case files use it:
// a packed ellipse is relaxed in its equal-area circle and stretched back onto the ellipse,
// keeping its particles, masses and rest, and moving them by a fraction of a spacing; with no
// steps, no surface tension or a lattice fill it leaves the fill alone.
#include "meniscus/sim/relax.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/diagnostics.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

Case drop_case_file(long steps) {
  Case c = testing::read_shipped_case("oscillating_drop_2d.toml");
  c.relax.steps = steps;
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
  const Case c = drop_case_file(200);
  EXPECT_TRUE(relaxes_body(c, 0));
  const ParticleStore<2> packed = fill_bodies<2>(c);
  ParticleStore<2> relaxed = packed;
  const RelaxReport r = relax_bodies<2>(c, relaxed);
  ASSERT_TRUE(r.ran);
  // The damped drop does not come to the tolerance's 1e-4 m/s (a persistent imbalance:
  // docs/validation.md, "A relaxed start for the 2D drops"), so all the steps run.
  EXPECT_EQ(r.steps, 200);
  EXPECT_GT(r.final_max_speed, c.relax.tolerance);
  const double acoustic_step = c.time.cfl * c.smoothing_length() / c.fluid.sound_speed;
  EXPECT_NEAR(r.simulated_time / (200 * acoustic_step), 1.0, 1e-3);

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
  // drop keeps the packing's (measured 1.0005 of it; the circle would be 1 / 1.21 of it).
  const double ellipse = std::pow(c.bodies[0].semi_axes[0] / c.bodies[0].semi_axes[1], 2);
  EXPECT_NEAR(moment_ratio(packed, c) / ellipse, 1.0, 1e-2);
  EXPECT_NEAR(moment_ratio(relaxed, c) / moment_ratio(packed, c), 1.0, 1e-3);
  // The continuity density keeps the relaxed densities, which differ from the uniform start.
  const auto [lo, hi] =
      std::minmax_element(relaxed.density.begin(), relaxed.density.begin() + relaxed.owned);
  EXPECT_DOUBLE_EQ(*lo, r.min_density);
  EXPECT_DOUBLE_EQ(*hi, r.max_density);
  EXPECT_GT(*hi - *lo, 0.0);
}

TEST(Relaxation, LeavesTheFillAloneWithoutStepsTensionOrACurvedNonLatticeBody) {
  for (int variant = 0; variant < 3; ++variant) {
    Case c = drop_case_file(200);
    if (variant == 0) c.relax.steps = 0;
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
  Case square = drop_case_file(200);
  square.bodies[0].shape = "rectangle";
  square.bodies[0].size = {8e-3, 8e-3};
  EXPECT_FALSE(relaxes_body(square, 0));
}

}  // namespace
}  // namespace meniscus
