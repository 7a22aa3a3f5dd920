#pragma once
// Taking a spurious rotation out of each connected piece of fluid. Two parts of the method
// change a piece's angular momentum although no outside torque acts on it: the paper's surface
// force (not pairwise, surface_force.hpp) and particle shifting (it moves particles without
// their velocities, particle_shifting.hpp). Both corrections are the same rigid rotation,
// computed here once:
//   for each piece p, with weights w_i over the particles selected by include(i),
//     c = sum w_i x_i / sum w_i,   r_i = x_i - c,   I = sum w_i (|r_i|^2 1 - r_i r_i^T),
//     Q = sum_i moment(i, r_i)                          (the angular quantity to remove),
//     s = -I^-1 Q,  and target_i += s x r_i  on the selected particles.
// Then sum_i w_i r_i x (s x r_i) = I s = -Q removes Q exactly, and sum_i w_i (s x r_i) = 0
// adds nothing to the linear momentum. In 2D the vectors are lifted to 3D and only the z parts
// are used.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/vector.hpp"
#include "meniscus/physics/connected_pieces.hpp"

namespace meniscus {

struct PieceRotation {
  std::vector<double> weight;
  std::vector<Vec<3>> centroid;  // 2D uses the first two components
  std::vector<Vec<3>> moment;    // Q of each piece, then its rotation s; 2D: z only
  std::vector<Mat<3>> inertia;   // 2D: (2, 2) only
};

// Returns the largest |Q| removed. Serial sums: independent of the thread count.
template <int Dim, class Include, class Weight, class Moment>
double remove_piece_rotation(const std::vector<Vec<Dim>>& position, std::size_t owned,
                             const ConnectedPieces& pieces, Include include, Weight weight,
                             Moment moment, std::vector<Vec<Dim>>& target, PieceRotation& w) {
  const std::size_t count = pieces.count();
  w.weight.assign(count, 0.0);
  w.centroid.assign(count, Vec<3>::Zero());
  w.moment.assign(count, Vec<3>::Zero());
  w.inertia.assign(count, Mat<3>::Zero());
  for (std::size_t i = 0; i < owned; ++i) {
    if (!include(i)) continue;
    const std::uint32_t p = pieces.piece(i);
    w.weight[p] += weight(i);
    w.centroid[p] += weight(i) * lift<Dim>(position[i]);
  }
  for (std::size_t p = 0; p < count; ++p) {
    if (w.weight[p] > 0.0) w.centroid[p] /= w.weight[p];
  }
  for (std::size_t i = 0; i < owned; ++i) {
    if (!include(i)) continue;
    const std::uint32_t p = pieces.piece(i);
    const Vec<3> r = lift<Dim>(position[i]) - w.centroid[p];
    w.moment[p] += moment(i, r);
    w.inertia[p] += weight(i) * (r.squaredNorm() * Mat<3>::Identity() - r * r.transpose());
  }
  double largest = 0.0;
  for (std::size_t p = 0; p < count; ++p) {
    largest = std::max(largest, w.moment[p].norm());
    if constexpr (Dim == 2) {
      const double i_zz = w.inertia[p](2, 2);
      w.moment[p] = i_zz > 0.0 ? Vec<3>(0.0, 0.0, -w.moment[p].z() / i_zz) : Vec<3>::Zero();
    } else {
      // A piece whose selected particles lie on a line has a singular inertia: nothing to take.
      const Eigen::FullPivLU<Mat<3>> lu(w.inertia[p]);
      w.moment[p] = lu.rank() == 3 ? Vec<3>(-lu.solve(w.moment[p])) : Vec<3>::Zero();
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    if (!include(i)) continue;
    const std::uint32_t p = pieces.piece(i);
    const Vec<3> s_cross_r = w.moment[p].cross(lift<Dim>(position[i]) - w.centroid[p]);
    target[i] += s_cross_r.template head<Dim>();
  }
  return largest;
}

}  // namespace meniscus
