// The surface force (Eq 7) and what is built around it: its magnitude and direction on a drop,
// the closed-surface sum against the 2 pi (2D) and 4 pi (3D) of a closed curve / surface, the
// momentum correction (net force removed to round-off, per connected piece), and momentum
// conservation in a short collision with and without the correction.
#include "meniscus/physics/surface_force.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <numbers>

#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/simulation.hpp"
#include "drop_dynamics_support.hpp"

namespace meniscus {
namespace {

// The drop of the dynamics tests with the paper's method on the concentric layers of the
// relaxed fill, net force removed per piece: these tests look at the force itself, at the first
// evaluation, and set the delta they examine.
Case drop_case(int dim, double radius, double sigma = 2.5) {
  Case c = testing::surface_drop_case(dim, radius, 2.5e-4, 1.0, 0.0, sigma);
  c.method = kPaperMethod;
  apply_method_preset(c);
  c.bodies[0].fill = "relaxed";
  c.surface.momentum_correction = "per_piece";
  return c;
}

// Sum over surface particles of the force per particle projected on the inward radial
// direction, divided by sigma: 2 pi for any closed curve (the integral of kappa ds), 8 pi R for
// a sphere of radius R (total curvature 2/R over area 4 pi R^2).
template <int Dim>
double inward_force_over_sigma(const Simulation<Dim>& sim, double sigma) {
  const auto& p = sim.particles();
  double sum = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    if (!p.surface[i]) continue;
    sum += -p.volume[i] * p.body_force[i].dot(p.position[i].normalized()) / sigma;
  }
  return sum;
}

TEST(SurfaceForce, PerParticleForceIsSigmaKappaDxInward2d) {
  const Case c = drop_case(2, 4.0e-3);
  Simulation<2> sim(c, fill_bodies<2>(c));
  const auto& p = sim.particles();
  std::size_t surface = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    if (!p.surface[i]) {
      EXPECT_EQ(p.body_force[i], Vec<2>::Zero());
      continue;
    }
    ++surface;
    const Vec<2> force = p.volume[i] * p.body_force[i];
    // sigma kappa dx per particle along -n (inward on a convex surface).
    EXPECT_NEAR(force.norm(), 2.5 * p.curvature[i] * 2.5e-4, 1e-12);
    EXPECT_LT(force.dot(p.normal[i]), 0.0);
  }
  EXPECT_GT(surface, 80u);
  // Closed curve: sum of kappa ds = 2 pi; the particles' patches dx are the layer's spacing.
  const double total = inward_force_over_sigma(sim, 2.5);
  std::printf("2D drop R = 16 dx: sum of inward force / sigma = %.4f (2 pi = %.4f)\n", total,
              2 * std::numbers::pi);
  EXPECT_NEAR(total, 2 * std::numbers::pi, 0.03 * 2 * std::numbers::pi);
}

TEST(SurfaceForce, ClosedSphereSumsToEightPiR) {
  // With the paper's patch dx^2 and with the measured one (delta = "patch").
  for (const char* delta : {"spacing", "patch"}) {
    Case c = drop_case(3, 2.0e-3);
    c.surface.delta = delta;
    Simulation<3> sim(c, fill_bodies<3>(c));
    // The outer layer sits half a spacing inside the sphere.
    const double layer = 2.0e-3 - 0.5 * 2.5e-4;
    const double total = inward_force_over_sigma(sim, 2.5) / layer;
    std::printf("3D drop R = 8 dx, delta %s: sum of inward force / (sigma R_layer) = %.4f "
                "(8 pi = %.4f)\n", delta, total, 8 * std::numbers::pi);
    EXPECT_NEAR(total, 8 * std::numbers::pi, 0.03 * 8 * std::numbers::pi) << delta;
  }
}

// A ring of `n` surface particles on a circle of radius R, exact curvature and normals.
ParticleStore<2> ring_of(int n, double radius, double h) {
  ParticleStore<2> ring;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    const Vec<2> x = radius * Vec<2>(std::cos(a), std::sin(a));
    ring.add(x, Vec<2>::Zero(), 1.0, 1000.0, 0);
    ring.surface.back() = 1;
    ring.normal.back() = x.normalized();
    ring.curvature.back() = 1.0 / radius;
    ring.volume.back() = h * h;
  }
  return ring;
}

// The inward forces' sum over the ring, over sigma: 2 pi for a closed ring with Eq 7 exact.
double inward_sum_over_sigma(const ParticleStore<2>& ring, double sigma) {
  double total = 0.0;
  for (std::size_t i = 0; i < ring.owned; ++i) {
    total += -ring.volume[i] * ring.body_force[i].dot(ring.normal[i]) / sigma;
  }
  return total;
}

TEST(SurfaceForce, MeasuredPatchKeepsTheClosedSumWhereTheSurfaceSpreads) {
  // A ring of surface particles spaced s along a circle of radius R = 16 h, curvature and
  // normals exact: with delta = "patch" the inward forces sum to 2 pi sigma whatever s is; the
  // paper's patch dx would give 2 pi dx / s on a surface that has stretched.
  const double h = 2.5e-4, radius = 16 * h, sigma = 2.5;
  std::printf("ring of R = 16 h: sum of inward force / sigma with the measured patch\n");
  for (const double spacing : {1.0, 1.2, 1.4, 1.7}) {
    const auto n = static_cast<int>(std::round(2 * std::numbers::pi * radius / (spacing * h)));
    ParticleStore<2> ring = ring_of(n, radius, h);
    CellList<2> cells;
    cells.build(ring.position, ring.owned, 2.0 * h * 1.04);
    surface_tension_force_measured_patch(ring, cells, h, sigma);
    const double total = inward_sum_over_sigma(ring, sigma);
    std::printf("  spacing %.1f h (%d particles): %.4f (2 pi = %.4f)\n", spacing, n, total,
                2 * std::numbers::pi);
    EXPECT_NEAR(total, 2 * std::numbers::pi, 0.01 * 2 * std::numbers::pi) << spacing;
  }
}

template <int Dim>
Vec<Dim> net_force(const ParticleStore<Dim>& p) {
  Vec<Dim> f = Vec<Dim>::Zero();
  for (std::size_t i = 0; i < p.owned; ++i) f += p.volume[i] * p.body_force[i];
  return f;
}

template <int Dim>
double force_scale(const ParticleStore<Dim>& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) s += (p.volume[i] * p.body_force[i]).norm();
  return s;
}

// Two drops of different sizes a spacing apart, as one piece: no symmetry cancels the net
// surface force (a single filled body is symmetric about its centre, and so is its force).
Case pair_case() {
  Case c = drop_case(2, 2.0e-3);
  BodySpec b = c.bodies[0];
  b.radius = 1.2e-3;
  b.center = {2.0e-3 + 1.2e-3 + 0.1e-3, 0.4e-3};  // rims 0.1 mm apart
  c.bodies.push_back(b);
  // A third, apart: a second piece.
  b.radius = 1.0e-3;
  b.center = {0.0, 5.0e-3};
  c.bodies.push_back(b);
  return c;
}

TEST(SurfaceForce, CorrectionRemovesTheNetForceOfEachPiece) {
  Case c = pair_case();
  c.surface.momentum_correction = "none";
  Simulation<2> raw(c, fill_bodies<2>(c));
  c.surface.momentum_correction = "per_piece";
  Simulation<2> corrected(c, fill_bodies<2>(c));
  EXPECT_EQ(corrected.pieces().count(), 2u);  // the touching pair and the lone drop
  const double scale = force_scale(raw.particles());
  const double before = net_force(raw.particles()).norm() / scale;
  const double after = net_force(corrected.particles()).norm() / scale;
  std::printf("net surface force / sum |F|: %.3e without the correction, %.3e with it\n", before,
              after);
  EXPECT_GT(before, 1e-6);  // the paper's force does not sum to zero by itself
  EXPECT_LT(after, 1e-14);
  // Each piece on its own is free of net force.
  for (std::uint32_t piece = 0; piece < corrected.pieces().count(); ++piece) {
    Vec<2> f = Vec<2>::Zero();
    const auto& p = corrected.particles();
    for (std::size_t i = 0; i < p.owned; ++i) {
      if (corrected.pieces().piece(i) == piece) f += p.volume[i] * p.body_force[i];
    }
    EXPECT_LT(f.norm() / scale, 1e-14);
  }
}

// Net torque of the surface force of each piece about the origin, and the scale sum |x| |F|.
template <int Dim>
std::pair<std::vector<double>, double> piece_torques(const Simulation<Dim>& sim) {
  const auto& p = sim.particles();
  std::vector<Vec<3>> torque(sim.pieces().count(), Vec<3>::Zero());
  double scale = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec<3> x = Vec<3>::Zero(), f = Vec<3>::Zero();
    x.head<Dim>() = p.position[i];
    f.head<Dim>() = p.volume[i] * p.body_force[i];
    torque[sim.pieces().piece(i)] += x.cross(f);
    scale += x.norm() * f.norm();
  }
  std::vector<double> norms;
  for (const Vec<3>& t : torque) norms.push_back(t.norm());
  return {norms, scale};
}

TEST(SurfaceForce, AngularCorrectionRemovesTheNetTorqueOfEachPiece) {
  Case c = pair_case();
  c.surface.momentum_correction = "per_piece";
  Simulation<2> force_only(c, fill_bodies<2>(c));
  c.surface.momentum_correction = "per_piece_angular";
  Simulation<2> angular(c, fill_bodies<2>(c));
  const auto [before, scale] = piece_torques(force_only);
  const auto [after, scale_after] = piece_torques(angular);
  const double force_scale_ = force_scale(angular.particles());
  std::printf("largest net surface torque of a piece / sum |x| |F|: %.3e with the force "
              "correction, %.3e with the angular one\n",
              *std::max_element(before.begin(), before.end()) / scale,
              *std::max_element(after.begin(), after.end()) / scale_after);
  EXPECT_GT(*std::max_element(before.begin(), before.end()), 1e-9 * scale);
  for (const double t : after) EXPECT_LT(t, 1e-14 * scale_after);
  // The rotation force adds no net force.
  EXPECT_LT(net_force(angular.particles()).norm() / force_scale_, 1e-14);
}

TEST(SurfaceForce, PiecesFollowContact) {
  Case c = drop_case(2, 1.0e-3);
  c.surface.momentum_correction = "per_piece";  // the pieces are labelled for the correction
  BodySpec b = c.bodies[0];
  b.center = {1.9e-3 + 2.0e-3, 0.0};  // gap 1.9 mm: apart
  c.bodies.push_back(b);
  Simulation<2> apart(c, fill_bodies<2>(c));
  EXPECT_EQ(apart.pieces().count(), 2u);
  c.bodies[1].center = {2.0e-3 + 0.05e-3, 0.0};  // outer layers 1.2 dx apart: in contact
  Simulation<2> touching(c, fill_bodies<2>(c));
  EXPECT_EQ(touching.pieces().count(), 1u);
}

// A short off-centre collision (two drops approaching along y, offset in x): linear momentum
// is conserved to round-off with the correction, and drifts without it.
template <int Dim>
double collision_momentum_drift(const std::string& correction) {
  Case c = drop_case(Dim, 1.5e-3, 0.25);
  c.discretization.spacing = 2.5e-4;
  c.fluid.viscosity = 0.1;
  c.surface.momentum_correction = correction;
  BodySpec a = c.bodies[0];
  a.center.assign(Dim, 0.0);
  a.center[1] = -1.75e-3;
  a.velocity.assign(Dim, 0.0);
  a.velocity[1] = 0.5;
  BodySpec b = a;
  b.radius = 1.0e-3;  // unequal drops: no symmetry cancels the net surface force
  b.center[0] = 1.0e-3;
  // Rims 2 dx apart in 2D (they meet within the 400 steps), half a spacing in 3D (in contact).
  b.center[1] = a.center[1] + a.radius + b.radius + (Dim == 2 ? 5.0e-4 : 1.25e-4);
  b.velocity[1] = -0.5;
  c.bodies = {a, b};
  Simulation<Dim> sim(c, fill_bodies<Dim>(c));
  const auto d0 = sim.diagnostics();
  double mass_speed = 0.0;
  for (std::size_t i = 0; i < sim.particles().owned; ++i) {
    mass_speed += sim.particles().mass[i] * sim.particles().velocity[i].norm();
  }
  double drift = 0.0;
  for (int s = 0; s < (Dim == 2 ? 400 : 60); ++s) {
    sim.step();
    drift = std::max(drift, (sim.diagnostics().momentum - d0.momentum).norm() / mass_speed);
  }
  return drift;
}

TEST(SurfaceForce, CollisionConservesMomentumWithTheCorrection2d) {
  const double with = collision_momentum_drift<2>("per_piece");
  const double without = collision_momentum_drift<2>("none");
  std::printf("2D collision, max |P - P0| / sum m|v| over 400 steps: %.3e corrected, %.3e "
              "uncorrected\n", with, without);
  EXPECT_LT(with, 1e-13);
  EXPECT_GT(without, 10.0 * with);
}

TEST(SurfaceForce, CollisionConservesMomentumWithTheCorrection3d) {
  const double with = collision_momentum_drift<3>("per_piece");
  const double without = collision_momentum_drift<3>("none");
  std::printf("3D collision, max |P - P0| / sum m|v| over 60 steps: %.3e corrected, %.3e "
              "uncorrected\n", with, without);
  EXPECT_LT(with, 1e-13);
  EXPECT_GT(without, 10.0 * with);
}

}  // namespace
}  // namespace meniscus
