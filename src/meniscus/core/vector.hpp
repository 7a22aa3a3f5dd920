#pragma once
// Small fixed-size vectors and matrices: the dimension is a template parameter everywhere.
#include "meniscus/core/eigen.hpp"

namespace meniscus {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;

// Angular momentum is a scalar in 2D (z component) and a vector in 3D.
template <int Dim>
using AngularVec = Eigen::Matrix<double, Dim == 2 ? 1 : 3, 1>;

template <int Dim>
inline AngularVec<Dim> cross(const Vec<Dim>& a, const Vec<Dim>& b) {
  if constexpr (Dim == 2) {
    return AngularVec<2>(a.x() * b.y() - a.y() * b.x());
  } else {
    return a.cross(b);
  }
}

// A 2D vector as a 3D one in the z = 0 plane (3D vectors unchanged), for sums that carry a
// rotation in both dimensions (piece_rotation.hpp).
template <int Dim>
inline Vec<3> lift(const Vec<Dim>& v) {
  Vec<3> out = Vec<3>::Zero();
  out.template head<Dim>() = v;
  return out;
}

}  // namespace meniscus
