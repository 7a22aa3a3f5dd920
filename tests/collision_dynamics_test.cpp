// The paper's 2D collisions (Fig 13) as their case files run them, at sqrt 2 times their spacing
// (874 particles) and to their full 70 ms: the merged drop stretches to about five times its
// width and pulls back, and it must stay one body through that. Asserted: no particle without
// another within 2 dx at the end, the kinetic plus surface energy never 5 % above its start (the
// surface force converts surface energy, it must not make energy), volume within 1 %, linear
// momentum to round-off and, off centre, angular momentum within 1 % (the targets).
// Measured with the method: none off, the energy at most its start and 0.55 (head-on) / 0.66
// (off centre) of it at 70 ms, volume 0.14 / 0.09 %, linear momentum 1e-15 of M0 v, angular
// momentum 3.3e-6 of L0. With the 3D shifting strength, 0.01, the stretched neck tears
// (docs/method.md, "Shifting").
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "drop_dynamics_support.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

class Collision2d : public ::testing::TestWithParam<const char*> {};

TEST_P(Collision2d, CaseFileAtCoarserSpacingStaysOneBodyToItsEnd) {
  Case c = testing::read_shipped_case(GetParam());
  ASSERT_EQ(c.time.end, 0.07);
  ASSERT_EQ(c.bodies.size(), 2u);
  // dx sqrt 2, the drops moved apart along y so that their surfaces are still 3 dx apart; the
  // offset across (the impact parameter) stays the case file's.
  const double dx = c.discretization.spacing * std::sqrt(2.0);
  c.discretization.spacing = dx;
  for (auto& body : c.bodies)
    body.center[1] = std::copysign(body.radius + 1.5 * dx, body.center[1]);
  const bool off_centre = c.bodies[0].center[0] != c.bodies[1].center[0];
  Simulation<2> sim(c, fill_bodies<2>(c));
  const auto d0 = sim.diagnostics();
  const double energy0 = d0.kinetic_energy + d0.surface_energy;
  double max_energy = 0.0, volume_drift = 0.0, momentum_drift = 0.0, angular_drift = 0.0;
  while (sim.time() < c.time.end * (1.0 - 1e-12)) {
    sim.step(c.time.end);
    const auto d = sim.diagnostics();
    max_energy = std::max(max_energy, (d.kinetic_energy + d.surface_energy) / energy0);
    volume_drift = std::max(volume_drift, std::abs(d.volume / d0.volume - 1.0));
    momentum_drift = std::max(momentum_drift, (d.momentum - d0.momentum).norm() / (d0.mass * 0.5));
    angular_drift = std::max(angular_drift, (d.angular_momentum - d0.angular_momentum).norm() /
                                                d0.angular_momentum.norm());
  }
  const auto d = sim.diagnostics();
  const FlyingParticles off = testing::flying_particles(sim, dx);
  const double energy_end = (d.kinetic_energy + d.surface_energy) / energy0;
  // Head-on, L0 is round-off and the ratio means nothing.
  const std::string angular =
      off_centre ? fmt::format("; angular momentum drift {:.3g} of L0", angular_drift) : "";
  std::printf(
      "%s, %zu particles, to %.0f ms: %zu particles off; kinetic + surface energy at most "
      "%.3f of its start, %.3f at the end; volume drift %.3g; momentum drift %.2g of M0 v%s\n",
      GetParam(), sim.particles().owned, 1e3 * d.time, off.flying, max_energy, energy_end,
      volume_drift, momentum_drift, angular.c_str());
  EXPECT_EQ(off.flying, 0u);
  EXPECT_LT(max_energy, 1.05);  // the measured area carries a noise of about 1 %
  EXPECT_LT(energy_end, 0.8);
  EXPECT_LT(volume_drift, 0.01);
  EXPECT_LT(momentum_drift, 1e-13);
  if (off_centre) {
    EXPECT_LT(angular_drift, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCaseFiles, Collision2d,
                         ::testing::Values("collision_head_on_2d.toml",
                                           "collision_off_center_2d.toml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param).find("off_center") != std::string::npos
                                      ? std::string("OffCentre")
                                      : std::string("HeadOn");
                         });

}  // namespace
}  // namespace meniscus
