// Particle shifting and its angular-momentum correction (particle_shifting.hpp): shifting moves
// particles without their velocities, so it changes each piece's angular momentum; the
// correction gives it back exactly and leaves the linear momentum alone.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/connected_pieces.hpp"
#include "meniscus/physics/particle_shifting.hpp"
#include "test_support.hpp"

namespace meniscus {
namespace {

struct PieceMomenta {
  std::vector<Vec<3>> angular;  // about the origin
  std::vector<Vec<3>> linear;
  double angular_scale = 0.0;   // sum m |x| |v|
  double linear_scale = 0.0;    // sum m |v|
};

template <int Dim>
PieceMomenta momenta(const ParticleStore<Dim>& s, const ConnectedPieces& pieces) {
  PieceMomenta out;
  out.angular.assign(pieces.count(), Vec<3>::Zero());
  out.linear.assign(pieces.count(), Vec<3>::Zero());
  for (std::size_t i = 0; i < s.owned; ++i) {
    const Vec<3> x = lift<Dim>(s.position[i]), v = lift<Dim>(s.velocity[i]);
    out.angular[pieces.piece(i)] += s.mass[i] * x.cross(v);
    out.linear[pieces.piece(i)] += s.mass[i] * v;
    out.angular_scale += s.mass[i] * x.norm() * v.norm();
    out.linear_scale += s.mass[i] * v.norm();
  }
  return out;
}

// Two disordered drops, apart, each spinning and drifting with noise on top: a shift that is
// not small and velocities with no symmetry to hide a wrong sum.
template <int Dim>
ParticleStore<Dim> two_spinning_drops(double dx) {
  ParticleStore<Dim> a = testing::lattice_drop<Dim>(dx, Dim == 2 ? 8.0 : 4.5, 1000.0);
  ParticleStore<Dim> s;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int drop = 0; drop < 2; ++drop) {
    Vec<Dim> centre = Vec<Dim>::Zero();
    centre[0] = (drop == 0 ? -12.0 : 12.0) * dx;
    const double spin = drop == 0 ? 300.0 : -200.0;  // rad/s about z
    for (std::size_t i = 0; i < a.size(); ++i) {
      Vec<Dim> x = a.position[i], v = Vec<Dim>::Zero();
      for (int d = 0; d < Dim; ++d) x[d] += 0.15 * dx * u(rng);
      v[0] = -spin * x[1];
      v[1] = spin * x[0];
      if constexpr (Dim == 3) v[2] = 50.0 * x[0];  // a second axis of rotation in 3D
      for (int d = 0; d < Dim; ++d) v[d] += 0.1 * u(rng) + (drop == 0 ? 0.2 : -0.3);
      s.add(x + centre, v, a.mass[i] * (1.0 + 0.1 * u(rng)), 1000.0, drop);
      s.volume.back() = s.mass.back() / 1000.0;
    }
  }
  return s;
}

template <int Dim>
void expect_rotation_removed() {
  const double dx = 2.5e-4, h = dx;
  ParticleStore<Dim> s = two_spinning_drops<Dim>(dx);
  const CubicSpline<Dim> kernel(h);
  CellList<Dim> cells;
  cells.build(s.position, s.owned, kernel.support_radius());
  ConnectedPieces pieces;
  pieces.label(cells, s.owned);
  ASSERT_EQ(pieces.count(), 2u);
  const PieceMomenta before = momenta(s, pieces);

  std::vector<Vec<Dim>> shift;
  ParticleStore<Dim> uncorrected = s;
  const double largest = shift_particles(uncorrected, cells, kernel, 0.05, shift);
  EXPECT_GT(largest, 1e-3 * dx);
  s = uncorrected;
  PieceRotation work;
  const double removed = remove_shift_rotation(s, pieces, shift, work);
  EXPECT_GT(removed, 0.0);

  const PieceMomenta plain = momenta(uncorrected, pieces), fixed = momenta(s, pieces);
  for (std::size_t p = 0; p < 2; ++p) {
    const double gained = (plain.angular[p] - before.angular[p]).norm() / before.angular_scale;
    const double left = (fixed.angular[p] - before.angular[p]).norm() / before.angular_scale;
    const double linear = (fixed.linear[p] - before.linear[p]).norm() / before.linear_scale;
    std::printf("%dD piece %zu: angular momentum change / sum m|x||v| %.2e shifted, %.2e "
                "corrected; linear %.2e\n", Dim, p, gained, left, linear);
    EXPECT_GT(gained, 1e-6);  // the shift does change it: the test has something to remove
    EXPECT_LT(left, 1e-15);
    EXPECT_LT(linear, 1e-15);
  }
  // Positions are the shifted ones; only velocities changed, and by a rigid rotation of each
  // piece, small beside the velocities themselves.
  double largest_change = 0.0, largest_speed = 0.0;
  for (std::size_t i = 0; i < s.owned; ++i) {
    EXPECT_EQ(s.position[i], uncorrected.position[i]);
    largest_change = std::max(largest_change, (s.velocity[i] - uncorrected.velocity[i]).norm());
    largest_speed = std::max(largest_speed, s.velocity[i].norm());
  }
  EXPECT_GT(largest_change, 0.0);
  EXPECT_LT(largest_change, 1e-2 * largest_speed);
}

TEST(ShiftRotation, RemovesEachPiecesAngularMomentumGain2D) { expect_rotation_removed<2>(); }
TEST(ShiftRotation, RemovesEachPiecesAngularMomentumGain3D) { expect_rotation_removed<3>(); }

}  // namespace
}  // namespace meniscus
