#pragma once
// Golden-spiral (Fibonacci) points on the unit sphere: n points spread evenly, each standing for
// an area 4 pi / n. Used for sample balls (surface/sample_layouts_3d.cpp) and for evaluating a
// fitted outline over all directions (validation/outline_roundness.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "meniscus/core/vector.hpp"

namespace meniscus {

inline constexpr double kGoldenAngle = std::numbers::pi * (3.0 - 2.2360679774997896964);  // pi (3 - sqrt 5)

// emit(point) for each of the n points, from the north pole down.
template <class Emit>
void fibonacci_sphere(std::size_t n, Emit&& emit) {
  for (std::size_t k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * static_cast<double>(k) + 1.0) / static_cast<double>(n);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = kGoldenAngle * static_cast<double>(k);
    emit(Vec<3>(s * std::cos(phi), s * std::sin(phi), z));
  }
}

}  // namespace meniscus
