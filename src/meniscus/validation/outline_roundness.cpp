#include "meniscus/validation/outline_roundness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/fibonacci_sphere.hpp"
#include "meniscus/core/vector.hpp"

namespace meniscus {
namespace {

// The exponents of the monomials u_x^a u_y^b (u_z^c) of degree exactly L and L - 1.
template <int Dim>
std::vector<std::array<int, Dim>> outline_exponents(int degree) {
  std::vector<std::array<int, Dim>> out;
  for (const int total : {degree, degree - 1}) {
    for (int a = total; a >= 0; --a) {
      if constexpr (Dim == 2) {
        out.push_back({a, total - a});
      } else {
        for (int b = total - a; b >= 0; --b) out.push_back({a, b, total - a - b});
      }
    }
  }
  return out;
}

template <int Dim>
double monomial(const Vec<Dim>& u, const std::array<int, Dim>& e) {
  double v = 1.0;
  for (int d = 0; d < Dim; ++d) v *= std::pow(u[d], e[static_cast<std::size_t>(d)]);
  return v;
}

// Evenly spread unit directions: angles in 2D, a Fibonacci lattice on the sphere in 3D.
template <int Dim>
std::vector<Vec<Dim>> spread_directions() {
  std::vector<Vec<Dim>> out;
  if constexpr (Dim == 2) {
    constexpr int n = 3600;
    for (int k = 0; k < n; ++k) {
      const double t = 2.0 * std::numbers::pi * k / n;
      out.push_back(Vec<2>(std::cos(t), std::sin(t)));
    }
  } else {
    fibonacci_sphere(20000, [&](const Vec<3>& u) { out.push_back(u); });
  }
  return out;
}

template <int Dim>
OutlineRoundness fit(const FramePositions& frame, int degree) {
  const std::size_t n = frame.size();
  const auto at = [&](std::size_t i) {
    Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = frame.coordinates[i * Dim + static_cast<std::size_t>(d)];
    return x;
  };
  Vec<Dim> centre = Vec<Dim>::Zero();
  for (std::size_t i = 0; i < n; ++i) centre += at(i);
  centre /= static_cast<double>(std::max<std::size_t>(n, 1));
  const auto exponents = outline_exponents<Dim>(degree);
  const auto functions = static_cast<Eigen::Index>(exponents.size());
  std::vector<std::size_t> surface;
  for (std::size_t i = 0; i < n; ++i)
    if (frame.surface[i] != 0 && (at(i) - centre).norm() > 0.0) surface.push_back(i);
  OutlineRoundness r;
  r.surface_particles = surface.size();
  r.degree = degree;
  if (surface.size() < 3 * exponents.size()) {
    throw std::invalid_argument(fmt::format(
        "outline roundness: {} surface particles, fewer than three per fitted function ({})",
        surface.size(), 3 * exponents.size()));
  }
  const auto rows = static_cast<Eigen::Index>(surface.size());
  // The surface particles' radii about `centre` and their unit directions (one per column).
  Eigen::VectorXd radius(rows);
  Eigen::Matrix<double, Dim, Eigen::Dynamic> direction(Dim, rows);
  const auto sample = [&] {
    for (Eigen::Index k = 0; k < rows; ++k) {
      const Vec<Dim> x = at(surface[static_cast<std::size_t>(k)]) - centre;
      radius[k] = x.norm();
      direction.col(k) = x / radius[k];
    }
  };
  // The centre the outline is round about: a shift s of the centre adds s . u to r(u), so the
  // centre moves by the degree-1 part of r until that part is gone (from the centroid of all
  // particles, which particles' differing masses or a lattice's edge can put off by a fraction
  // of a spacing: 2 % of aspect ratio at R = 16 dx).
  for (int pass = 0; pass < 20; ++pass) {
    sample();
    Eigen::MatrixXd linear(rows, Dim + 1);
    linear.col(0).setOnes();
    linear.rightCols<Dim>() = direction.transpose();
    const Vec<Dim> shift = linear.colPivHouseholderQr().solve(radius).template tail<Dim>();
    centre += shift;
    if (shift.norm() < 1e-9 * radius.mean()) break;
  }
  sample();
  Eigen::MatrixXd a(rows, functions);
  for (Eigen::Index k = 0; k < rows; ++k) {
    for (Eigen::Index f = 0; f < functions; ++f)
      a(k, f) = monomial<Dim>(direction.col(k), exponents[static_cast<std::size_t>(f)]);
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(radius);
  r.residual_rms = std::sqrt((a * c - radius).squaredNorm() / static_cast<double>(rows));

  static const std::vector<Vec<Dim>> directions = spread_directions<Dim>();
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const Vec<Dim>& u : directions) {
    double v = 0.0;
    for (Eigen::Index f = 0; f < functions; ++f)
      v += c[f] * monomial<Dim>(u, exponents[static_cast<std::size_t>(f)]);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  r.mean_radius = sum / static_cast<double>(directions.size());
  r.min_radius = lo;
  r.max_radius = hi;
  if (lo > 0.0) r.aspect_ratio = hi / lo;
  return r;
}

}  // namespace

OutlineRoundness outline_roundness(const FramePositions& frame, int degree) {
  if (frame.surface.size() != frame.size()) {
    throw std::invalid_argument("outline roundness: the frame has no surface column");
  }
  if (degree < 2) {
    throw std::invalid_argument(fmt::format("outline roundness: degree {} is below 2", degree));
  }
  return frame.dimension == 3 ? fit<3>(frame, degree) : fit<2>(frame, degree);
}

}  // namespace meniscus
