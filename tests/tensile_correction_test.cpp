// Monaghan's (2000) artificial stress ([discretization] tensile_correction, momentum.hpp): under
// negative pressure a close pair repels instead of attracting, and the term keeps momentum.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "meniscus/physics/momentum.hpp"
#include "test_support.hpp"

namespace meniscus {
namespace {

constexpr double kDx = 1e-3, kRho0 = 1000.0;

// Accelerations of the particles in `store` at the pressures `pressure`, body forces zero.
template <int Dim>
std::vector<Vec<Dim>> accelerations(ParticleStore<Dim> store, const std::vector<double>& pressure,
                                    double tensile) {
  const CubicSpline<Dim> kernel(kDx);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, kernel.support_radius());
  for (std::size_t i = 0; i < store.size(); ++i) {
    const double rho = store.density[i];
    store.volume[i] = store.mass[i] / rho;
    store.inv_density2[i] = 1.0 / (rho * rho);
    store.pressure_term[i] = pressure[i] * store.inv_density2[i];
    store.body_force[i] = Vec<Dim>::Zero();
  }
  SphParams params = testing::pair_loop_params(kDx, kRho0);
  params.tensile_correction = tensile;
  momentum_and_xsph(store, cells, kernel, params);
  return store.acceleration;
}

TEST(TensileCorrection, AClosePairUnderTensionRepelsInsteadOfAttracting) {
  ParticleStore<2> pair;
  pair.add(Vec<2>(0.0, 0.0), Vec<2>::Zero(), kRho0 * kDx * kDx, kRho0, 0);
  pair.add(Vec<2>(0.5 * kDx, 0.0), Vec<2>::Zero(), kRho0 * kDx * kDx, kRho0, 0);
  const std::vector<double> tension = {-1000.0, -1000.0};
  // x component of particle 0's acceleration: negative is towards particle 1.
  const double plain = accelerations(pair, tension, 0.0)[0].x();
  const double corrected = accelerations(pair, tension, 0.2)[0].x();
  std::printf("  pair 0.5 dx apart at p = -1 kPa: a_x = %.4g (plain), %.4g (epsilon 0.2) m/s^2\n",
              plain, corrected);
  EXPECT_GT(plain, 0.0);  // the tensile instability: the pair pulls together
  EXPECT_LT(corrected, 0.0);
  // Under compression the term is off: the same pair at +1 kPa is untouched.
  const std::vector<double> compression = {1000.0, 1000.0};
  EXPECT_EQ(accelerations(pair, compression, 0.2)[0].x(),
            accelerations(pair, compression, 0.0)[0].x());
}

template <int Dim>
void expect_momentum_kept() {
  ParticleStore<Dim> drop = testing::lattice_drop<Dim>(kDx, Dim == 2 ? 10.0 : 5.0, kRho0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2 * kDx, 0.2 * kDx), p(-3000.0, 500.0);
  for (auto& x : drop.position) {
    for (int d = 0; d < Dim; ++d) x[d] += jitter(rng);
  }
  std::vector<double> pressure(drop.size());
  for (double& v : pressure) v = p(rng);
  const auto plain = accelerations(drop, pressure, 0.0);
  const auto corrected = accelerations(drop, pressure, 0.2);
  Vec<Dim> net = Vec<Dim>::Zero();
  double magnitude = 0.0, changed = 0.0;
  for (std::size_t i = 0; i < drop.size(); ++i) {
    net += drop.mass[i] * corrected[i];
    magnitude += drop.mass[i] * corrected[i].norm();
    changed = std::max(changed, (corrected[i] - plain[i]).norm() / plain[i].norm());
  }
  std::printf("  %dD jittered drop, random pressures: |sum m a| / sum m |a| = %.3g, largest "
              "change of a particle's acceleration %.3g\n", Dim, net.norm() / magnitude, changed);
  EXPECT_LT(net.norm(), 1e-13 * magnitude);
  EXPECT_GT(changed, 0.1);  // the term is active here
}

TEST(TensileCorrection, KeepsMomentumToRoundOff2d) { expect_momentum_kept<2>(); }
TEST(TensileCorrection, KeepsMomentumToRoundOff3d) { expect_momentum_kept<3>(); }

}  // namespace
}  // namespace meniscus
