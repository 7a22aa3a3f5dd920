// Cubic spline kernel: normalisation and moments by quadrature on a lattice, 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>

#include "meniscus/kernels/cubic_spline.hpp"

namespace meniscus {
namespace {

// Sums f(x) dx^Dim over a lattice fine enough to resolve the kernel, offset by `shift`.
template <int Dim, class F>
double lattice_sum(double h, double dx, const Vec<Dim>& shift, F&& f) {
  const int n = static_cast<int>(std::ceil(2.0 * h / dx)) + 1;
  double sum = 0.0;
  Eigen::Matrix<int, Dim, 1> k = Eigen::Matrix<int, Dim, 1>::Constant(-n);
  while (true) {
    sum += f(Vec<Dim>(k.template cast<double>() * dx + shift));
    int d = 0;
    while (d < Dim && ++k[d] > n) k[d++] = -n;
    if (d == Dim) break;
  }
  return sum * std::pow(dx, Dim);
}

template <int Dim>
void expect_unit_integral_and_zero_first_moment() {
  const double h = 0.7;
  const CubicSpline<Dim> w(h);
  for (const double dx : {h / 10.0, h / 40.0}) {
    const Vec<Dim> shift = Vec<Dim>::Constant(0.3 * dx);  // not centred on a lattice point
    const double integral = lattice_sum<Dim>(h, dx, shift, [&](const Vec<Dim>& x) { return w.value(x.norm()); });
    EXPECT_NEAR(integral, 1.0, 1e-3) << "dx = " << dx;
    for (int d = 0; d < Dim; ++d) {
      const double first = lattice_sum<Dim>(h, dx, Vec<Dim>::Zero(),
                                            [&](const Vec<Dim>& x) { return x[d] * w.value(x.norm()); });
      EXPECT_NEAR(first, 0.0, 1e-14);
    }
    // The gradient integrates to zero and its first moment is -I (int x grad W = -I).
    const double moment = lattice_sum<Dim>(h, dx, shift, [&](const Vec<Dim>& x) { return x[0] * w.gradient(x)[0]; });
    EXPECT_NEAR(moment, -1.0, 2e-3);
  }
}

TEST(Kernel, UnitIntegralAndZeroFirstMoment2D) { expect_unit_integral_and_zero_first_moment<2>(); }
TEST(Kernel, UnitIntegralAndZeroFirstMoment3D) { expect_unit_integral_and_zero_first_moment<3>(); }

template <int Dim>
void expect_gradient_antisymmetric_and_consistent() {
  const CubicSpline<Dim> w(1.3);
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec<Dim> x = Vec<Dim>::Random() * 1.6;
    const Vec<Dim> g = w.gradient(x);
    EXPECT_EQ(g, -w.gradient(Vec<Dim>(-x)));  // exact: grad_i W_ij = -grad_j W_ji
    // Central difference of the value.
    for (int d = 0; d < Dim; ++d) {
      const double e = 1e-6;
      Vec<Dim> xp = x, xm = x;
      xp[d] += e;
      xm[d] -= e;
      EXPECT_NEAR(g[d], (w.value(xp.norm()) - w.value(xm.norm())) / (2 * e), 1e-6);
    }
  }
  EXPECT_EQ(w.value(2.6), 0.0);
  EXPECT_EQ(w.value(3.0), 0.0);
  EXPECT_EQ(w.derivative_over_r(2.6), 0.0);
  EXPECT_GT(w.value(2.59), 0.0);
}

TEST(Kernel, GradientAntisymmetricAndConsistent2D) { expect_gradient_antisymmetric_and_consistent<2>(); }
TEST(Kernel, GradientAntisymmetricAndConsistent3D) { expect_gradient_antisymmetric_and_consistent<3>(); }

TEST(Kernel, ContinuousAtTheJoin) {
  const CubicSpline<3> w(1.0);
  EXPECT_NEAR(w.value(1.0 - 1e-12), w.value(1.0 + 1e-12), 1e-10);
  EXPECT_NEAR(w.derivative_over_r(1.0 - 1e-12), w.derivative_over_r(1.0 + 1e-12), 1e-10);
}

}  // namespace
}  // namespace meniscus
