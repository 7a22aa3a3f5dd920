// The energy budget of the surface force (diagnostics.csv: surface_work, surface_energy): the
// interface area it is measured with, and a reduced 3D head-on collision in which the force
// must not do more work than the surface energy the merger releases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "drop_dynamics_support.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/simulation.hpp"
#include "shipped_cases.hpp"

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
// radius (r = h, --set surface.detection_radius=1) this run fails all three bounds: the surface
// force does 1.0e-4 J while only 7.8e-6 J is released (packing holes inside the drops flagged as
// surface, Eq 7 acting on them), and the kinetic energy reaches 1.05e-4 J. With the case file's
// r = 1.3 h: 6.8e-5 J of work against 7.8e-5 J released, kinetic energy 9.3e-5 J.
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

}  // namespace
}  // namespace meniscus
