#pragma once
// Cubic spline kernel (Monaghan & Lattanzio 1985; Monaghan 1992, Eq 2.6), support radius 2h.
//   W(q) = sigma_d / h^d * { 1 - 3/2 q^2 + 3/4 q^3   0 <= q < 1
//                           { 1/4 (2 - q)^3           1 <= q < 2
//                           { 0                       q >= 2,     q = r / h
// Normalisation sigma_d: 10 / (7 pi) in 2D, 1 / pi in 3D, so that the integral of W is one.
#include <numbers>

#include "meniscus/core/vector.hpp"

namespace meniscus {

template <int Dim>
class CubicSpline {
 public:
  static constexpr double kSupport = 2.0;  // in units of h

  explicit CubicSpline(double h)
      : h_(h), inv_h_(1.0 / h), norm_(normalisation() / power_h(h)), grad_norm_(norm_ * inv_h_) {}

  double h() const { return h_; }
  double support_radius() const { return kSupport * h_; }
  double smoothing_length() const { return h_; }

  // W(r, h).
  double value(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return norm_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double t = 2.0 - q;
    return norm_ * 0.25 * t * t * t;
  }

  // dW/dr divided by r, so that grad_i W_ij = x_ij * derivative_over_r(r_ij). Finite at r = 0.
  double derivative_over_r(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    double dwdq;
    if (q < 1.0) {
      // d/dq (1 - 1.5 q^2 + 0.75 q^3) / q = -3 + 2.25 q
      return grad_norm_ * inv_h_ * (-3.0 + 2.25 * q);
    }
    const double t = 2.0 - q;
    dwdq = -0.75 * t * t;
    return grad_norm_ * dwdq / (q * h_);
  }

  // W and dW/dr / r together, sharing q and the branch (pair loops that need both).
  struct ValueAndDerivative {
    double value;
    double derivative_over_r;
  };
  ValueAndDerivative value_and_derivative_over_r(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return {0.0, 0.0};
    if (q < 1.0) {
      return {norm_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q), grad_norm_ * inv_h_ * (-3.0 + 2.25 * q)};
    }
    const double t = 2.0 - q;
    return {norm_ * 0.25 * t * t * t, grad_norm_ * (-0.75 * t * t) / (q * h_)};
  }

  // grad_i W(x_i - x_j): x_ij = x_i - x_j.
  Vec<Dim> gradient(const Vec<Dim>& x_ij) const {
    const double r = x_ij.norm();
    return x_ij * derivative_over_r(r);
  }

  static constexpr double normalisation() {
    if constexpr (Dim == 1) return 2.0 / 3.0;
    if constexpr (Dim == 2) return 10.0 / (7.0 * std::numbers::pi);
    return 1.0 / std::numbers::pi;
  }

 private:
  static double power_h(double h) {
    double p = 1.0;
    for (int d = 0; d < Dim; ++d) p *= h;
    return p;
  }

  double h_, inv_h_, norm_, grad_norm_;
};

}  // namespace meniscus
