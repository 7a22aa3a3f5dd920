#pragma once
// The radius of the disc (2D, V an area) or ball (3D) of volume V, the "equal-volume" radius of
// a drop: 2D R = sqrt(V / pi), 3D R = cbrt(3 V / (4 pi)).
#include <cmath>
#include <numbers>

namespace meniscus {

inline double ball_radius(int dimension, double volume) {
  return dimension == 2 ? std::sqrt(volume / std::numbers::pi)
                        : std::cbrt(3.0 * volume / (4.0 * std::numbers::pi));
}

}  // namespace meniscus
