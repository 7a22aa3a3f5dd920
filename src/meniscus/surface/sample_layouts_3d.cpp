// Ball layouts for the 3D detection and curvature tests (paper Figs 7-8).
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/fibonacci_sphere.hpp"
#include "meniscus/surface/sample_layouts.hpp"

namespace meniscus {
namespace {

SampleSet<3> shell_ball(std::size_t n) {
  SampleSet<3> set;
  const double d = std::sqrt(4.0 * std::numbers::pi / static_cast<double>(n));
  set.spacing = d;
  const double mass = d * d * d;
  auto add = [&](const Vec<3>& x, Truth t) {
    set.store.add(x, Vec<3>::Zero(), mass, 1.0, 0);
    set.truth.push_back(t);
  };
  fibonacci_sphere(n, [&](const Vec<3>& x) { add(x, Truth::kSurface); });
  // Inner shells at 1 - k d, each turned by its own rotation so that no two shells put their
  // spiral points along the same radii.
  const double golden = kGoldenAngle;
  for (int k = 1;; ++k) {
    const double r = 1.0 - k * d;
    if (r < 0.5 * d) {
      add(Vec<3>::Zero(), Truth::kInterior);  // the last radius is below d/2: one centre particle
      break;
    }
    const auto count =
        static_cast<std::size_t>(std::lround(4.0 * std::numbers::pi * r * r / (d * d)));
    const Vec<3> axis(std::cos(golden * k) * std::sin(1.0 + k),
                      std::sin(golden * k) * std::sin(1.0 + k), std::cos(1.0 + k));
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(golden * k + 0.5, axis.normalized()).toRotationMatrix();
    fibonacci_sphere(std::max<std::size_t>(count, 1),
                     [&](const Vec<3>& x) { add(r * (rot * x), Truth::kInterior); });
  }
  return set;
}

SampleSet<3> lattice_ball(std::size_t n) {
  // Spacing from the expected count of the outer layer 1 - d/2 < |x| < 1:
  // n = (4 pi / 3) (1 - (1 - d/2)^3) / d^3, decreasing in d; solved by bisection.
  auto expected = [](double d) {
    const double in = 1.0 - 0.5 * d;
    return 4.0 * std::numbers::pi / 3.0 * (1.0 - in * in * in) / (d * d * d);
  };
  double lo = 1e-4, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (expected(mid) > static_cast<double>(n) ? lo : hi) = mid;
  }
  const double d = 0.5 * (lo + hi);
  SampleSet<3> set;
  set.spacing = d;
  const double mass = d * d * d;
  const int m = static_cast<int>(std::ceil(1.0 / d)) + 1;
  for (int i = -m; i < m; ++i) {
    for (int j = -m; j < m; ++j) {
      for (int k = -m; k < m; ++k) {
        const Vec<3> x = (Vec<3>(i, j, k) + Vec<3>::Constant(0.5)) * d;
        const double depth = 1.0 - x.norm();
        if (depth <= 0.0) continue;
        set.store.add(x, Vec<3>::Zero(), mass, 1.0, 0);
        set.truth.push_back(depth < 0.5 * d ? Truth::kSurface
                                            : (depth > d ? Truth::kInterior : Truth::kEither));
      }
    }
  }
  return set;
}

}  // namespace

template <>
SampleSet<3> sample_ball<3>(Layout layout, std::size_t surface_particles) {
  if (surface_particles < 12) {
    throw std::invalid_argument("sample_ball (3D): need at least 12 surface particles");
  }
  return layout == Layout::kShell ? shell_ball(surface_particles) : lattice_ball(surface_particles);
}

}  // namespace meniscus
