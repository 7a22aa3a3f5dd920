// The packed core under held layers (relax.packing_rings): the outer layers are exactly the
// layered fill's rings / shells, the core stays inside them, the count matches the volume, the
// core's spacing is even (summation number density) and no pair comes closer than the cubic
// spline's repulsion holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/setup/body_fitted.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/setup/shapes.hpp"

namespace meniscus {
namespace {

using std::numbers::pi;

template <int Dim>
Shape<Dim> ball(double radius) {
  return Shape<Dim>(ShapeKind::kEllipsoid, Vec<Dim>::Zero(), Vec<Dim>::Constant(radius), 1e-9);
}

// Points whose distance from the centre is r to 1e-9.
template <int Dim>
long count_at_radius(const std::vector<Vec<Dim>>& p, double r) {
  return std::count_if(p.begin(), p.end(), [&](const Vec<Dim>& x) { return std::abs(x.norm() - r) < 1e-9; });
}

template <int Dim>
double closest_pair(const std::vector<Vec<Dim>>& p) {
  double d = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) d = std::min(d, (p[i] - p[j]).norm());
  }
  return d;
}

// Summation number density times the particle volume dx^(Dim-1) dr at the points within
// `inside` of the centre: 1 where the spacing is even.
template <int Dim>
std::pair<double, double> number_density_range(const std::vector<Vec<Dim>>& p, double dx, double dr,
                                               double inside) {
  const CubicSpline<Dim> w(dx);
  double lo = 1e300, hi = -1e300;
  for (const Vec<Dim>& x : p) {
    if (x.norm() > inside) continue;
    double n = 0.0;
    for (const Vec<Dim>& y : p) n += w.value((x - y).norm());
    lo = std::min(lo, n * std::pow(dx, Dim - 1) * dr);
    hi = std::max(hi, n * std::pow(dx, Dim - 1) * dr);
  }
  return {lo, hi};
}

// The layered fill's point count on layer radius r: 2D an even count spaced dx, 3D area / dx^2.
template <int Dim>
long layer_count(double r, double dx) {
  if constexpr (Dim == 2) return 2 * std::lround(pi * r / dx);
  return std::lround(4.0 * pi * r * r / (dx * dx));
}

// A ball of `radius` spacings whose layered plan has `layers` layers (K = round(R - 1/2)),
// packed under `rings` of them.
template <int Dim>
void expect_packed_under_held_layers(double radius, long layers, int rings, int sweeps,
                                     double closest) {
  const double dx = 1.0;
  const auto p = ringed_packing(ball<Dim>(radius), dx, rings, sweeps);
  const double dr = (radius - 0.5 * dx) / static_cast<double>(layers);
  const long innermost = layers - rings + 1;
  for (long k = innermost; k <= layers; ++k) {
    const double r = static_cast<double>(k) * dr;
    EXPECT_EQ(count_at_radius(p, r), layer_count<Dim>(r, dx)) << "layer " << k;
  }
  // The core stays half a layer spacing inside the innermost held layer.
  double core = 0.0;
  for (const auto& x : p) {
    if (x.norm() < static_cast<double>(innermost) * dr - 1e-9) core = std::max(core, x.norm());
  }
  EXPECT_LT(core, static_cast<double>(innermost) * dr - 0.6 * dx);
  // Every particle has the volume of a layer particle, dx^(Dim-1) dr.
  const double ball_volume = Dim == 2 ? pi * radius * radius : 4.0 / 3.0 * pi * std::pow(radius, 3);
  EXPECT_NEAR(static_cast<double>(p.size()) * dr / ball_volume, 1.0, 0.01 * (Dim - 1));
  EXPECT_GT(closest_pair(p), closest * dx);
  // Even spacing where the kernel support lies in the core and the held layers (the outer
  // layer itself is short of neighbours by construction).
  const auto [lo, hi] = number_density_range(p, dx, dr, radius - 2.5 * dx);
  EXPECT_GT(lo, 0.96);
  EXPECT_LT(hi, 1.04);
}

TEST(RingedPacking, OuterRingsAreTheLayersAndTheCorePacksInside2d) {
  expect_packed_under_held_layers<2>(16.0, 16, 3, 300, 0.75);
}

TEST(RingedPacking, OuterShellsAreTheLayersAndTheCorePacksInside3d) {
  expect_packed_under_held_layers<3>(7.2, 7, 2, 200, 0.7);
}

TEST(RingedPacking, StretchedOntoTheEllipseAndAllLayersWhenTheBodyHasNoMore) {
  const double dx = 1.0;
  const Shape<2> ellipse(ShapeKind::kEllipsoid, Vec<2>::Zero(), Vec<2>(8.8, 8.0 * 8.0 / 8.8), 1e-9);
  const auto p = ringed_packing(ellipse, dx, 1, 100);
  // The outer ring lies on the ellipse half a spacing (of the equal-area circle) inside.
  const double radius = 8.0, scale = (radius - 0.5 * dx) / radius;
  long on_layer = 0;
  for (const auto& x : p) {
    const double level = std::hypot(x.x() / (8.8 * scale), x.y() / (8.0 * 8.0 / 8.8 * scale));
    if (std::abs(level - 1.0) < 1e-9) ++on_layer;
  }
  EXPECT_EQ(on_layer, 2 * std::lround(pi * (radius - 0.5 * dx) / dx));
  // Asking for as many held layers as the body has gives the layered fill itself.
  const auto all = ringed_packing(ball<2>(4.0), dx, 4, 100);
  const auto layered = layered_points(ball<2>(4.0), dx);
  ASSERT_EQ(all.size(), layered.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], layered[i]);
}

TEST(RingedPacking, ReadFromTheCaseAndReportedByTheFill) {
  // A 2D drop of R = 16.4 dx with two held rings: the fill reports the
  // layout, and the outer ring is the layered fill's, on the ellipse half a spacing inside.
  const Case c = read_case_text(R"(
name = "rings"
dimension = 2
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
surface_tension = 2.5
[discretization]
spacing = 2.5e-4
density = "continuity"
[relax]
packing_rings = 2
[time]
end = 1.0e-3
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 4.1e-3
fill = "packed"
)",
                                "rings.toml");
  EXPECT_EQ(c.relax.packing_rings, 2);
  FillReport report;
  const ParticleStore<2> store = fill_bodies<2>(c, &report);
  ASSERT_EQ(report.bodies.size(), 1u);
  EXPECT_EQ(report.bodies[0].layout, "layers+packed");
  const double dx = 2.5e-4, dr = (4.1e-3 - 0.5 * dx) / 16.0;  // round(15.9) layers
  std::vector<Vec<2>> points(store.position.begin(), store.position.begin() + store.owned);
  EXPECT_EQ(count_at_radius(points, 16.0 * dr), layer_count<2>(16.0 * dr, dx));
  EXPECT_EQ(count_at_radius(points, 15.0 * dr), layer_count<2>(15.0 * dr, dx));
}

}  // namespace
}  // namespace meniscus
