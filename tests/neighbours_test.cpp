// Cell-linked list against a brute-force O(N^2) search, on random and lattice sets, 2D and 3D,
// built by cell scan and from a wider list.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {
namespace {

template <int Dim>
std::vector<Vec<Dim>> random_points(std::size_t n, double side, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5 * side, 0.5 * side);
  std::vector<Vec<Dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < Dim; ++d) p[d] = u(rng);
  return x;
}

template <int Dim>
std::vector<Vec<Dim>> lattice_points(int per_side, double dx) {
  std::vector<Vec<Dim>> x;
  Eigen::Matrix<int, Dim, 1> k = Eigen::Matrix<int, Dim, 1>::Zero();
  while (true) {
    x.push_back(k.template cast<double>() * dx);
    int d = 0;
    while (d < Dim && ++k[d] >= per_side) k[d++] = 0;
    if (d == Dim) break;
  }
  return x;
}

// The rows of `cells` hold exactly the j != i within `radius`.
template <int Dim>
void expect_rows_match_brute_force(const CellList<Dim>& cells, const std::vector<Vec<Dim>>& x,
                                   std::size_t owned, double radius) {
  ASSERT_EQ(cells.owned(), owned);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < owned; ++i) {
    std::vector<std::uint32_t> expected;
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j != i && (x[i] - x[j]).squaredNorm() < radius * radius) expected.push_back(static_cast<std::uint32_t>(j));
    }
    auto got_span = cells.neighbours(i);
    std::vector<std::uint32_t> got(got_span.begin(), got_span.end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, expected) << "particle " << i;
    pairs += expected.size();
  }
  EXPECT_EQ(cells.total_pairs(), pairs);
}

template <int Dim>
void expect_matches_brute_force(const std::vector<Vec<Dim>>& x, std::size_t owned, double radius) {
  CellList<Dim> cells;
  cells.build(x, owned, radius);
  expect_rows_match_brute_force(cells, x, owned, radius);
  // cell_order is a permutation of all particles.
  std::vector<std::uint32_t> order = cells.cell_order();
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
}

TEST(Neighbours, RandomSetMatchesBruteForce2D) {
  expect_matches_brute_force<2>(random_points<2>(3000, 1.0, 1), 3000, 0.04);
}
TEST(Neighbours, RandomSetMatchesBruteForce3D) {
  expect_matches_brute_force<3>(random_points<3>(3000, 1.0, 2), 3000, 0.12);
}
TEST(Neighbours, LatticeMatchesBruteForce2D) {
  // Radius exactly 2 dx: lattice points at exactly the radius are excluded (strict <).
  expect_matches_brute_force<2>(lattice_points<2>(40, 0.25), 1600, 0.5);
  expect_matches_brute_force<2>(lattice_points<2>(40, 0.25), 1600, 0.55);
}
TEST(Neighbours, LatticeMatchesBruteForce3D) {
  expect_matches_brute_force<3>(lattice_points<3>(12, 0.25), 1728, 0.5);
  expect_matches_brute_force<3>(lattice_points<3>(12, 0.25), 1728, 0.55);
}
TEST(Neighbours, PointsJustInsideTheRadiusAreFound) {
  // Lattice points at 2 dx, 3 dx and sqrt(5) dx, a hair inside the radius: at the edge of the
  // scanned cells.
  for (const double radius : {0.5 * (1 + 1e-13), 0.75 * (1 + 1e-13), 0.5590169943749475}) {
    expect_matches_brute_force<2>(lattice_points<2>(30, 0.25), 900, radius);
    expect_matches_brute_force<3>(lattice_points<3>(12, 0.25), 1728, radius);
  }
}
TEST(Neighbours, RowsWithinAWiderListMatchBruteForce) {
  auto x = random_points<3>(3000, 1.0, 5);
  CellList<3> wide, within;
  wide.build(x, 2500, 0.14);
  within.build_within(wide, x, 0.12);
  expect_rows_match_brute_force(within, x, 2500, 0.12);
  EXPECT_DOUBLE_EQ(within.radius(), 0.12);
  EXPECT_TRUE(within.cell_order().empty());
  // Each row keeps the wider row's order: it is a subsequence of it.
  for (std::size_t i = 0; i < 2500; ++i) {
    const auto outer = wide.neighbours(i);
    std::size_t k = 0;
    for (const std::uint32_t j : within.neighbours(i)) {
      while (k < outer.size() && outer[k] != j) ++k;
      ASSERT_LT(k, outer.size()) << "particle " << i;
    }
  }
  auto y = random_points<2>(2000, 1.0, 6);
  CellList<2> wide2, within2;
  wide2.build(y, y.size(), 0.05);
  within2.build_within(wide2, y, 0.05);  // the same radius: the same rows
  expect_rows_match_brute_force(within2, y, y.size(), 0.05);
  EXPECT_THROW(within2.build_within(wide2, y, 0.06), std::invalid_argument);
}
TEST(Neighbours, GhostsAreFoundButGetNoRow) {
  auto x = random_points<3>(2000, 1.0, 3);
  expect_matches_brute_force<3>(x, 1500, 0.15);
}
TEST(Neighbours, CoincidentParticlesAreNeighbours) {
  std::vector<Vec<2>> x = {Vec<2>(0, 0), Vec<2>(0, 0), Vec<2>(1, 1)};
  expect_matches_brute_force<2>(x, 3, 0.5);
}
TEST(Neighbours, EscapedParticleIsReported) {
  auto x = random_points<3>(100, 1.0, 4);
  x[7] = Vec<3>(1e6, 0, 0);
  CellList<3> cells;
  EXPECT_THROW(cells.build(x, x.size(), 0.01), std::runtime_error);
}

}  // namespace
}  // namespace meniscus
