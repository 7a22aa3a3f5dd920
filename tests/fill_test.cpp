// Shapes and the lattice fill: exact counts of rectangles and boxes, circle counts against the
// area, symmetry about the centre, rigid rotation, boundary tolerance, and the particle counts
// printed in the case files' headers.
#include "meniscus/setup/fill.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/setup/shapes.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;

constexpr double kDx = 2.5e-4;

BodySpec body_2d(const std::string& shape, std::vector<double> center = {0.0, 0.0}) {
  BodySpec b;
  b.shape = shape;
  b.center = std::move(center);
  b.velocity = {0.0, 0.0};
  b.angular_velocity = {0.0};
  b.fill = "lattice";
  return b;
}

BodySpec body_3d(const std::string& shape, std::vector<double> center = {0.0, 0.0, 0.0}) {
  BodySpec b;
  b.shape = shape;
  b.center = std::move(center);
  b.velocity = {0.0, 0.0, 0.0};
  b.angular_velocity = {0.0, 0.0, 0.0};
  b.fill = "lattice";
  return b;
}

Case case_of(int dimension, std::vector<BodySpec> bodies, double dx = kDx) {
  Case c;
  c.source = "test";
  c.name = "test";
  c.dimension = dimension;
  c.fluid.density = 1000.0;
  c.discretization.spacing = dx;
  c.bodies = std::move(bodies);
  return c;
}

std::size_t fill_count(const Case& c) {
  return c.dimension == 2 ? fill_bodies<2>(c).size() : fill_bodies<3>(c).size();
}

TEST(FillLattice, RectangleOfThirtySpacingsHasNineHundred) {
  BodySpec r = body_2d("rectangle", {1.0e-3, -2.0e-3});
  r.size = {30 * kDx, 30 * kDx};
  const auto store = fill_bodies<2>(case_of(2, {r}));
  EXPECT_EQ(store.size(), 900u);
  EXPECT_EQ(store.owned, 900u);
}

TEST(FillLattice, BoxOfTwentyFiveSpacingsHasTwentyFiveCubed) {
  BodySpec b = body_3d("box");
  b.size = {25 * kDx, 25 * kDx, 25 * kDx};
  EXPECT_EQ(fill_bodies<3>(case_of(3, {b})).size(), 15625u);
  b.size = {25 * kDx, 10 * kDx, 4 * kDx};
  EXPECT_EQ(fill_bodies<3>(case_of(3, {b})).size(), 25u * 10u * 4u);
}

TEST(FillLattice, CountDoesNotDependOnTheCentre) {
  // The shape is tested on offsets from the centre, so no rounding of centre + offset can move
  // a point across the boundary.
  for (const double cx : {0.0, 0.1, 1.0 / 3.0, -7.77e-3}) {
    BodySpec r = body_2d("rectangle", {cx, 0.3});
    r.size = {31 * kDx, 31 * kDx};
    EXPECT_EQ(fill_bodies<2>(case_of(2, {r})).size(), 961u) << cx;
  }
  // Odd and even sides both come out exact: the phase follows the parity.
  for (const int n : {1, 2, 7, 30, 31}) {
    BodySpec r = body_2d("rectangle", {0.3, -0.1});
    r.size = {n * kDx, 3 * kDx};
    EXPECT_EQ(fill_bodies<2>(case_of(2, {r})).size(), static_cast<std::size_t>(3 * n)) << n;
  }
}

TEST(FillLattice, CircleCountMatchesArea) {
  // The lattice error is a perimeter effect (relative size ~ dx / R): within 1 % from R = 16 dx.
  for (const double radius : {4e-3, 4.15e-3, 8e-3}) {
    BodySpec c = body_2d("circle", {0.37e-3, 1.1e-3});
    c.radius = radius;
    const double expected = std::numbers::pi * radius * radius / (kDx * kDx);
    const auto n = static_cast<double>(fill_bodies<2>(case_of(2, {c})).size());
    EXPECT_NEAR(n, expected, 0.01 * expected) << radius;
  }
}

TEST(FillLattice, SphereCountMatchesVolume) {
  BodySpec s = body_3d("sphere");
  s.radius = 3.42e-3;
  const double expected = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius / kDx, 3);
  const auto n = static_cast<double>(fill_bodies<3>(case_of(3, {s})).size());
  EXPECT_NEAR(n, expected, 0.01 * expected);
}

template <int Dim>
void expect_symmetric(const ParticleStore<Dim>& store, const Shape<Dim>& shape, double dx) {
  // Every particle has its mirror image through the centre (to rounding of the positions).
  const Vec<Dim> center = shape.center();
  const Vec<Dim> phase = lattice_phase(shape, dx);
  std::vector<std::vector<long>> cells, mirrored;
  for (const auto& x : store.position) {
    std::vector<long> cell(Dim), mirror(Dim);
    for (int a = 0; a < Dim; ++a) {
      const double k = (x[a] - center[a]) / dx - phase[a];  // lattice index, an integer
      EXPECT_NEAR(k, std::round(k), 1e-6);
      cell[a] = std::lround(k);
      mirror[a] = -cell[a] - std::lround(2 * phase[a]);
    }
    cells.push_back(cell);
    mirrored.push_back(mirror);
  }
  std::sort(cells.begin(), cells.end());
  std::sort(mirrored.begin(), mirrored.end());
  EXPECT_EQ(cells, mirrored);
  Vec<Dim> mean = Vec<Dim>::Zero();
  for (const auto& x : store.position) mean += x;
  mean /= static_cast<double>(store.size());
  EXPECT_LT((mean - center).norm(), 1e-12);
}

TEST(FillLattice, SymmetricAboutTheCenter) {
  BodySpec e = body_2d("ellipse", {1.234e-3, -0.5e-3});
  e.semi_axes = {4.195235392680606e-3, 3.813850356982369e-3};
  const auto ellipse = Shape<2>::from_body(e, kDx);
  // One axis of each phase: 2a / dx = 33.6 rounds even, 2b / dx = 30.5 rounds odd.
  EXPECT_EQ(lattice_phase(ellipse, kDx), Vec<2>(0.5, 0.0));
  expect_symmetric<2>(fill_bodies<2>(case_of(2, {e})), ellipse, kDx);
  BodySpec s = body_3d("ellipsoid", {0.1e-3, 0.2e-3, -0.3e-3});
  s.semi_axes = {2e-3, 1.5e-3, 1.7e-3};
  expect_symmetric<3>(fill_bodies<3>(case_of(3, {s})), Shape<3>::from_body(s, kDx), kDx);
}

TEST(FillLattice, MassDensityAndBodyIndex) {
  BodySpec a = body_2d("circle", {-3e-3, 0.0});
  a.radius = 1e-3;
  BodySpec b = body_2d("rectangle", {3e-3, 0.0});
  b.size = {2e-3, 1e-3};
  const auto store = fill_bodies<2>(case_of(2, {a, b}));
  ASSERT_GT(store.size(), 0u);
  for (std::size_t i = 0; i < store.size(); ++i) {
    EXPECT_DOUBLE_EQ(store.mass[i], 1000.0 * kDx * kDx);
    EXPECT_DOUBLE_EQ(store.density[i], 1000.0);
    EXPECT_EQ(store.body[i], store.position[i].x() < 0 ? 0 : 1);
    EXPECT_EQ(store.id[i], static_cast<std::int64_t>(i));
  }
  EXPECT_EQ(std::count(store.body.begin(), store.body.end(), 1), 8 * 4);
}

TEST(FillLattice, VelocityIsTranslationPlusRotation2d) {
  BodySpec c = body_2d("circle", {1e-3, 2e-3});
  c.radius = 2e-3;
  c.velocity = {0.5, -0.25};
  c.angular_velocity = {3.0};
  const auto store = fill_bodies<2>(case_of(2, {c}));
  for (std::size_t i = 0; i < store.size(); ++i) {
    const Vec<2> r = store.position[i] - Vec<2>(1e-3, 2e-3);
    const Vec<2> expected = Vec<2>(0.5, -0.25) + 3.0 * Vec<2>(-r.y(), r.x());
    EXPECT_LT((store.velocity[i] - expected).norm(), 1e-12);
  }
}

TEST(FillLattice, VelocityIsTranslationPlusRotation3d) {
  BodySpec s = body_3d("sphere", {0.0, 1e-3, 0.0});
  s.radius = 1.5e-3;
  s.velocity = {0.0, 0.0, 1.0};
  s.angular_velocity = {1.0, -2.0, 0.5};
  const auto store = fill_bodies<3>(case_of(3, {s}));
  const Vec<3> omega(1.0, -2.0, 0.5);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const Vec<3> r = store.position[i] - Vec<3>(0.0, 1e-3, 0.0);
    const Vec<3> expected = Vec<3>(0.0, 0.0, 1.0) + omega.cross(r);
    EXPECT_LT((store.velocity[i] - expected).norm(), 1e-12);
  }
}

TEST(FillLattice, WrongDimensionIsRefused) {
  BodySpec c = body_2d("circle");
  c.radius = 1e-3;
  EXPECT_THROW(fill_bodies<3>(case_of(2, {c})), CaseError);
}

TEST(FillCaseFiles, HeaderCountsAreTheFilledCounts) {
  // Each case file states "# Particles: N (measured with fill_bodies)"; keep it true.
  const std::regex pattern(R"(# Particles: (\d+))");
  for (const auto& entry : fs::directory_iterator(testing::shipped_cases_dir())) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::smatch match;
    ASSERT_TRUE(std::regex_search(text, match, pattern));
    const Case c = read_case_file(entry.path());
    EXPECT_EQ(fill_count(c), std::stoul(match[1].str()));
    EXPECT_NEAR(estimate_particle_count(c), static_cast<double>(fill_count(c)),
                0.02 * static_cast<double>(fill_count(c)));
  }
}

TEST(ShapeContains, CircleBoundaryAndTolerance) {
  BodySpec c = body_2d("circle", {1.0, 2.0});
  c.radius = 1e-3;
  const auto shape = Shape<2>::from_body(c, kDx);
  EXPECT_TRUE(shape.contains(Vec<2>(1.0, 2.0)));
  EXPECT_TRUE(shape.contains(Vec<2>(1.0 + 0.999e-3, 2.0)));
  EXPECT_FALSE(shape.contains(Vec<2>(1.0 + 1e-3, 2.0)));  // on the boundary: outside
  EXPECT_FALSE(shape.contains_offset(Vec<2>(1e-3 - 0.5e-9 * kDx, 0.0)));  // within tolerance
  EXPECT_TRUE(shape.contains_offset(Vec<2>(1e-3 - 2e-9 * kDx, 0.0)));
  EXPECT_FALSE(shape.contains(Vec<2>(1.0 + 0.8e-3, 2.0 + 0.8e-3)));
}

TEST(ShapeContains, EllipseAndBox) {
  BodySpec e = body_2d("ellipse");
  e.semi_axes = {2e-3, 1e-3};
  const auto ellipse = Shape<2>::from_body(e, kDx);
  EXPECT_TRUE(ellipse.contains(Vec<2>(1.9e-3, 0.0)));
  EXPECT_FALSE(ellipse.contains(Vec<2>(0.0, 1.1e-3)));
  EXPECT_NEAR(ellipse.volume(), std::numbers::pi * 2e-6, 1e-18);

  BodySpec b = body_3d("box", {0.0, 0.0, 1.0});
  b.size = {2e-3, 4e-3, 6e-3};
  const auto box = Shape<3>::from_body(b, kDx);
  EXPECT_TRUE(box.contains(Vec<3>(0.99e-3, 1.99e-3, 1.0 + 2.99e-3)));
  EXPECT_FALSE(box.contains(Vec<3>(0.99e-3, 2.01e-3, 1.0)));
  EXPECT_NEAR(box.volume(), 48e-9, 1e-21);
}

TEST(ShapeBounds, BoundingBoxes) {
  BodySpec s = body_3d("ellipsoid", {1.0, 2.0, 3.0});
  s.semi_axes = {1.0, 2.0, 3.0};
  const auto shape = Shape<3>::from_body(s, kDx);
  EXPECT_EQ(shape.lower(), Vec<3>(0.0, 0.0, 0.0));
  EXPECT_EQ(shape.upper(), Vec<3>(2.0, 4.0, 6.0));
  BodySpec r = body_2d("rectangle", {0.0, 0.0});
  r.size = {2.0, 4.0};
  const auto rect = Shape<2>::from_body(r, kDx);
  EXPECT_EQ(rect.lower(), Vec<2>(-1.0, -2.0));
  EXPECT_EQ(rect.upper(), Vec<2>(1.0, 2.0));
  EXPECT_THROW(Shape<3>::from_body(r, kDx), std::invalid_argument);
}

TEST(ShapeGeometry, ValidateAcceptsTouchingBoxesAndRefusesOverlap) {
  // Two boxes sharing a face: their lattices do not interpenetrate.
  BodySpec a = body_2d("rectangle", {-5 * kDx, 0.0});
  a.size = {10 * kDx, 10 * kDx};
  BodySpec b = body_2d("rectangle", {5 * kDx, 0.0});
  b.size = {10 * kDx, 10 * kDx};
  EXPECT_NO_THROW(validate_geometry(case_of(2, {a, b})));
  b.center = {4 * kDx, 0.0};
  try {
    validate_geometry(case_of(2, {a, b}));
    ADD_FAILURE() << "expected an overlap";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "body[1]");
    EXPECT_NE(e.reason().find("overlaps body[0]"), std::string::npos) << e.reason();
  }
}

}  // namespace
}  // namespace meniscus
