// The viscous stress of Eq 6 on a linear velocity field, where the exact stress is uniform:
// the paper's SPH gradient is right in the interior and short on the free surface, the
// renormalised gradient ([discretization] viscous_gradient = "corrected") right everywhere.
#include "meniscus/physics/viscous_stress.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.hpp"

namespace meniscus {
namespace {

template <int Dim>
struct StressErrors {
  double interior = 0.0, surface = 0.0;  // max |tau - tau_exact| / |tau_exact|
};

template <int Dim>
StressErrors<Dim> stress_errors(bool corrected) {
  const double dx = 1e-3, mu = 0.1, radius_in_dx = Dim == 2 ? 12.0 : 7.0;
  auto store = testing::lattice_drop<Dim>(dx, radius_in_dx, 1000.0);
  Mat<Dim> a = Mat<Dim>::Zero();  // a strain, a rotation and a compression together
  a(0, 0) = 3.0;
  a(1, 1) = -1.0;
  a(0, 1) = 2.0;
  a(1, 0) = -0.5;
  for (std::size_t i = 0; i < store.size(); ++i) {
    store.velocity[i] = a * store.position[i];
    store.volume[i] = store.mass[i] / store.density[i];
  }
  const CubicSpline<Dim> kernel(dx);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, kernel.support_radius());
  viscous_stress(store, cells, kernel, mu, corrected);
  const Mat<Dim> exact =
      mu * (a + a.transpose()) - (2.0 / 3.0) * mu * a.trace() * Mat<Dim>::Identity();
  StressErrors<Dim> e;
  for (std::size_t i = 0; i < store.owned; ++i) {
    const double err = (store.stress[i] - exact).norm() / exact.norm();
    const double depth = radius_in_dx - store.position[i].norm() / dx;
    (depth > 2.0 ? e.interior : e.surface) = std::max(depth > 2.0 ? e.interior : e.surface, err);
  }
  return e;
}

template <int Dim>
void expect_corrected_gradient_exact() {
  const StressErrors<Dim> plain = stress_errors<Dim>(false), fixed = stress_errors<Dim>(true);
  std::printf("  %dD linear velocity, max relative stress error: plain %.3g inside, %.3g within "
              "2 dx of the surface; corrected %.3g, %.3g\n",
              Dim, plain.interior, plain.surface, fixed.interior, fixed.surface);
  // Inside, the plain gradient is off only by the lattice's gradient moment at h = dx
  // (sum V_j x_ij (x) grad W_ij = 0.987 I in 2D): measured 1.3 % (2D) and 2.0 % (3D).
  EXPECT_LT(plain.interior, 0.03);
  EXPECT_GT(plain.surface, 0.3);     // half the support is missing there
  EXPECT_LT(fixed.interior, 1e-12);  // exact for linear fields
  EXPECT_LT(fixed.surface, 1e-12);
}

TEST(ViscousStress, CorrectedGradientIsExactForLinearVelocity2d) { expect_corrected_gradient_exact<2>(); }
TEST(ViscousStress, CorrectedGradientIsExactForLinearVelocity3d) { expect_corrected_gradient_exact<3>(); }

}  // namespace
}  // namespace meniscus
