// The outline roundness of a frame (validation/outline_roundness.hpp) on synthetic drops: a
// circle and a sphere with their surface particles scattered about the surface give 1, the
// oscillating drops' ellipse and spheroid their 1.1, and a square and a cube far more than the
// 1.02 of the relaxation target, where the extent along the axes says 1. The frame parser's
// surface column, and bad input.
#include "meniscus/validation/outline_roundness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "meniscus/core/fibonacci_sphere.hpp"
#include "meniscus/core/vector.hpp"

namespace meniscus {
namespace {

constexpr double kDx = 2.5e-4;

void add(FramePositions& f, std::initializer_list<double> x, bool surface) {
  f.coordinates.insert(f.coordinates.end(), x);
  f.surface.push_back(surface ? 1 : 0);
}

// A lattice of interior particles inside `inside`, and `surface` particles placed by `outline`
// at evenly spread directions, each moved along its radius by up to +-`scatter` dx (uniform).
template <typename Inside, typename Outline>
FramePositions drop_2d(double half_width, Inside inside, Outline outline, int surface,
                       double scatter) {
  FramePositions f;
  f.dimension = 2;
  for (double x = -half_width; x <= half_width; x += kDx)
    for (double y = -half_width; y <= half_width; y += kDx)
      if (inside(x, y)) add(f, {x, y}, false);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jitter(-scatter * kDx, scatter * kDx);
  for (int k = 0; k < surface; ++k) {
    const double t = 2.0 * std::numbers::pi * (k + 0.5) / surface;
    const double r = outline(t) + jitter(random);
    add(f, {r * std::cos(t), r * std::sin(t)}, true);
  }
  return f;
}

// The same in 3D, surface directions on a Fibonacci lattice; outline(u) gives the radius.
template <typename Inside, typename Outline>
FramePositions drop_3d(double half_width, Inside inside, Outline outline, int surface,
                       double scatter) {
  FramePositions f;
  f.dimension = 3;
  for (double x = -half_width; x <= half_width; x += kDx)
    for (double y = -half_width; y <= half_width; y += kDx)
      for (double z = -half_width; z <= half_width; z += kDx)
        if (inside(x, y, z)) add(f, {x, y, z}, false);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> jitter(-scatter * kDx, scatter * kDx);
  fibonacci_sphere(static_cast<std::size_t>(surface), [&](const Vec<3>& u) {
    const Vec<3> x = (outline(u) + jitter(random)) * u;
    add(f, {x.x(), x.y(), x.z()}, true);
  });
  return f;
}

constexpr double kRadius = 16 * kDx;

TEST(OutlineRoundness, ScatteredCircleIsRound) {
  const FramePositions f = drop_2d(
      kRadius, [](double x, double y) { return std::hypot(x, y) < kRadius - kDx; },
      [](double) { return kRadius - 0.5 * kDx; }, 100, 0.15);
  const OutlineRoundness r = outline_roundness(f);
  EXPECT_EQ(r.surface_particles, 100u);
  EXPECT_EQ(r.degree, kOutlineDegree);
  // Scatter +-0.15 dx at R = 16 dx is +-0.9 % per particle; the fit leaves 0.6 % of it in the
  // outline (its 13 functions over 100 particles), well under the 2 % of the target.
  EXPECT_LT(r.aspect_ratio, 1.01);
  EXPECT_NEAR(r.mean_radius, kRadius - 0.5 * kDx, 0.02 * kDx);
  EXPECT_GT(r.residual_rms, 0.05 * kDx);  // the scatter stays in the residual
  EXPECT_LT(r.residual_rms, 0.1 * kDx);
}

TEST(OutlineRoundness, EllipseGivesItsAxisRatio) {
  const double a = kRadius * std::sqrt(1.1), b = kRadius / std::sqrt(1.1);
  const auto ellipse = [&](double t) {
    return a * b / std::hypot(b * std::cos(t), a * std::sin(t));
  };
  const FramePositions f = drop_2d(
      a, [&](double x, double y) { return std::hypot(x / (a - kDx), y / (b - kDx)) < 1.0; },
      ellipse, 100, 0.0);
  EXPECT_NEAR(outline_roundness(f).aspect_ratio, 1.1, 1e-3);
}

TEST(OutlineRoundness, SquareIsFarFromRound) {
  const double half = 15 * kDx;
  const auto square = [&](double t) {
    return half / std::max(std::abs(std::cos(t)), std::abs(std::sin(t)));
  };
  const FramePositions f = drop_2d(
      half - kDx, [](double, double) { return true; }, square, 120, 0.0);
  // Corner over mid-side is sqrt 2; the degree-6 outline rounds the corners off.
  const double aspect = outline_roundness(f).aspect_ratio;
  EXPECT_GT(aspect, 1.25);
  EXPECT_LT(aspect, std::sqrt(2.0));
}

TEST(OutlineRoundness, ScatteredSphereIsRound) {
  const double radius = 10 * kDx;
  const FramePositions f = drop_3d(
      radius, [&](double x, double y, double z) { return std::hypot(x, y, z) < radius - kDx; },
      [&](const Vec<3>&) { return radius - 0.5 * kDx; }, 1200, 0.15);
  const OutlineRoundness r = outline_roundness(f);
  EXPECT_EQ(r.surface_particles, 1200u);
  EXPECT_LT(r.aspect_ratio, 1.01);  // +-1.6 % per particle at R = 10 dx
  EXPECT_NEAR(r.mean_radius, radius - 0.5 * kDx, 0.02 * kDx);
}

TEST(OutlineRoundness, SpheroidGivesItsAxisRatio) {
  const double a = 10 * kDx * std::sqrt(1.1), b = 10 * kDx / std::sqrt(1.1);
  const auto spheroid = [&](const Vec<3>& u) {
    return 1.0 / std::sqrt((u.x() * u.x() + u.y() * u.y()) / (a * a) + u.z() * u.z() / (b * b));
  };
  const FramePositions f = drop_3d(
      a,
      [&](double x, double y, double z) {
        return std::hypot(x / (a - kDx), y / (a - kDx), z / (b - kDx)) < 1.0;
      },
      spheroid, 1200, 0.0);
  EXPECT_NEAR(outline_roundness(f).aspect_ratio, 1.1, 1e-3);
}

TEST(OutlineRoundness, CubeIsFarFromRound) {
  const double half = 8 * kDx;
  const auto cube = [&](const Vec<3>& u) { return half / u.cwiseAbs().maxCoeff(); };
  const FramePositions f = drop_3d(
      half - kDx, [](double, double, double) { return true; }, cube, 1500, 0.0);
  // Corner over face centre is sqrt 3; extent_x = extent_y = extent_z would say 1.
  const double aspect = outline_roundness(f).aspect_ratio;
  EXPECT_GT(aspect, 1.3);
  EXPECT_LT(aspect, std::sqrt(3.0));
}

TEST(OutlineRoundness, RefusesAFrameItCannotFit) {
  FramePositions f = drop_2d(
      kRadius, [](double, double) { return false; }, [](double) { return kRadius; }, 30, 0.0);
  // 13 functions at degree 6 need 39 surface particles.
  EXPECT_THROW(outline_roundness(f), std::invalid_argument);
  EXPECT_THROW(outline_roundness(f, 1), std::invalid_argument);
  f.surface.clear();
  EXPECT_THROW(outline_roundness(f), std::invalid_argument);
}

TEST(OutlineRoundness, FrameParserReadsTheSurfaceColumn) {
  const FramePositions f =
      parse_frame_positions("id,x,y,surface\n0,0,0,0\n1,1e-3,0,1\n", "frame.csv");
  ASSERT_EQ(f.surface.size(), 2u);
  EXPECT_EQ(f.surface[0], 0);
  EXPECT_EQ(f.surface[1], 1);
  EXPECT_TRUE(parse_frame_positions("x,y\n0,0\n", "frame.csv").surface.empty());
  try {
    parse_frame_positions("x,y,surface\n0,0,2\n", "frame.csv");
    FAIL() << "a surface flag of 2 was read";
  } catch (const FrameFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("frame.csv: line 2: column 'surface'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace meniscus
