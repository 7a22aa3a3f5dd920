#pragma once
// The first-order correction of SPH gradients (Bonet & Lok 1999): the moment matrix
//   M_i = -sum_j V_j x_ij (x) grad_i W_ij
// is the identity in a full kernel support and about half of it on a free surface; a gradient
// sum_j V_j (f_j - f_i) grad W_ij multiplied by M_i^-T is exact for every linear field f.

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/vector.hpp"

namespace meniscus {

// The inverse of the moment matrix, where it can be inverted: not an isolated particle, a
// pair or a straight filament, whose moments vanish across it (determinant below 1e-3, against
// 1 in a full support). Returns false there, and the caller keeps its plain gradient.
template <int Dim>
inline bool invert_moment(const Mat<Dim>& moment, Mat<Dim>& inverse) {
  bool invertible = false;
  double determinant = 0.0;
  moment.computeInverseAndDetWithCheck(inverse, determinant, invertible, 1e-3);
  return invertible;
}

}  // namespace meniscus
