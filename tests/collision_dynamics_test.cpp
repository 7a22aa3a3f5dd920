// The paper's 2D collisions (Fig 13) as their case files run them, at sqrt 2 times their spacing
// (846 particles) and to their full 70 ms: the merged drop stretches to about five times its
// width and pulls back, and it must stay one body through that. Asserted: no particle without
// another within 2 dx at the end, the kinetic plus surface energy never 5 % above its start (the
// surface force converts surface energy, it must not make energy), volume within 1 %, linear
// momentum to round-off and, off centre, angular momentum within 1 % (the targets).
// Measured on this machine with the case files' shifting 0.1 (2 threads, 10-11 s each): none off,
// the energy at most its start and 0.61 (head-on) / 0.70 (off centre) of it at 70 ms, volume
// 0.12 / 0.08 %, angular momentum 0.13 %. With the drops' shifting 0.01 both fail: the stretched
// neck tears, 394 / 180 particles are off at 70 ms and the energy ends at 5.6 / 4.4 times its
// start (docs/validation.md, "Twelfth stop").
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <string>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/simulation.hpp"
#include "meniscus/validation/flying_particles.hpp"

namespace meniscus {
namespace {

struct CollisionCase {
  const char* file;
  double offset_x;  // body centres at (-+offset_x, -+y): the impact parameter X / 2
};

// Names the case in gtest's messages instead of dumping the struct's bytes.
void PrintTo(const CollisionCase& c, std::ostream* os) { *os << c.file; }

class Collision2d : public ::testing::TestWithParam<CollisionCase> {};

TEST_P(Collision2d, CaseFileAtCoarserSpacingStaysOneBodyToItsEnd) {
  const CollisionCase& cc = GetParam();
  // dx sqrt 2, the surfaces still 3 dx apart at the start (as the case files' 3 dx).
  const double dx = 3.5355e-4;
  const double y = 4.15e-3 + 1.5 * dx;
  const Case c = read_case_file(std::filesystem::path(MENISCUS_SOURCE_DIR) / "cases" / cc.file,
                                {fmt::format("discretization.spacing={}", dx),
                                 fmt::format("body[0].center=[{}, {}]", -cc.offset_x, -y),
                                 fmt::format("body[1].center=[{}, {}]", cc.offset_x, y)});
  ASSERT_EQ(c.time.end, 0.07);
  Simulation<2> sim(c, fill_bodies<2>(c));
  const auto d0 = sim.diagnostics();
  const double energy0 = d0.kinetic_energy + d0.surface_energy;
  double max_energy = 0.0, volume_drift = 0.0, momentum_drift = 0.0, angular_drift = 0.0;
  auto track = [&](const Diagnostics<2>& d) {
    max_energy = std::max(max_energy, (d.kinetic_energy + d.surface_energy) / energy0);
    volume_drift = std::max(volume_drift, std::abs(d.volume / d0.volume - 1.0));
    momentum_drift = std::max(momentum_drift, (d.momentum - d0.momentum).norm() / (d0.mass * 0.5));
    angular_drift = std::max(angular_drift, (d.angular_momentum - d0.angular_momentum).norm() /
                                                d0.angular_momentum.norm());
  };
  while (sim.time() < c.time.end * (1.0 - 1e-12)) {
    sim.step(c.time.end);
    track(sim.diagnostics());
  }
  const auto d = sim.diagnostics();
  FramePositions frame;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int k = 0; k < 2; ++k) frame.coordinates.push_back(p.position[i][k]);
  const FlyingParticles off = count_flying_particles(frame, dx);
  const double energy_end = (d.kinetic_energy + d.surface_energy) / energy0;
  // Head-on, L0 is round-off and the ratio means nothing.
  const std::string angular =
      cc.offset_x > 0.0 ? fmt::format("; angular momentum drift {:.3g} of L0", angular_drift) : "";
  std::printf(
      "%s, %zu particles, to %.0f ms: %zu particles off; kinetic + surface energy at most "
      "%.3f of its start, %.3f at the end; volume drift %.3g; momentum drift %.2g of M0 v%s\n",
      cc.file, p.owned, 1e3 * d.time, off.flying, max_energy, energy_end, volume_drift,
      momentum_drift, angular.c_str());
  EXPECT_EQ(off.flying, 0u);
  EXPECT_LT(max_energy, 1.05);  // the measured area carries a noise of about 1 %
  EXPECT_LT(energy_end, 0.8);
  EXPECT_LT(volume_drift, 0.01);
  EXPECT_LT(momentum_drift, 1e-13);
  if (cc.offset_x > 0.0) {
    EXPECT_LT(angular_drift, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperCaseFiles, Collision2d,
                         ::testing::Values(CollisionCase{"collision_head_on_2d.toml", 0.0},
                                           CollisionCase{"collision_off_center_2d.toml", 2.075e-3}),
                         [](const ::testing::TestParamInfo<CollisionCase>& info) {
                           return info.param.offset_x > 0.0 ? std::string("OffCentre")
                                                            : std::string("HeadOn");
                         });

}  // namespace
}  // namespace meniscus
