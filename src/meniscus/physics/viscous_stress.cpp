#include "meniscus/physics/viscous_stress.hpp"

#include <cmath>

#include "meniscus/kernels/renormalisation.hpp"

namespace meniscus {
namespace {

template <int Dim, bool kCorrected>
void stress_pass(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                 const CubicSpline<Dim>& kernel, double viscosity) {
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xi = store.position[i];
    const Vec<Dim> vi = store.velocity[i];
    Mat<Dim> grad_v = Mat<Dim>::Zero();  // -(grad v)_ab accumulated as sum V_j v_ij,a dW_b
    Mat<Dim> moment = Mat<Dim>::Zero();  // -sum V_j x_ij (x) grad W_ij: I in a full support
    for (const std::uint32_t j : cells.neighbours(i)) {
      const Vec<Dim> x_ij = xi - store.position[j];
      const Vec<Dim> grad_w = kernel.gradient(x_ij);
      grad_v.noalias() += (store.volume[j] * (vi - store.velocity[j])) * grad_w.transpose();
      if constexpr (kCorrected) moment.noalias() -= (store.volume[j] * x_ij) * grad_w.transpose();
    }
    if constexpr (kCorrected) {
      // The gradient exact for linear fields, -sum V_j v_ij (x) (B_i grad W_ij) with B_i the
      // inverse of the moment matrix, where the moment matrix is invertible (not an isolated
      // particle, a pair or a straight filament); the plain gradient elsewhere.
      Mat<Dim> inverse;
      if (invert_moment(moment, inverse)) grad_v = grad_v * inverse;
    }
    const double divergence = -grad_v.trace();
    store.stress[i] = -viscosity * (grad_v + grad_v.transpose()) -
                      (2.0 / 3.0) * viscosity * divergence * Mat<Dim>::Identity();
  }
}

}  // namespace

template <int Dim>
void viscous_stress(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    const CubicSpline<Dim>& kernel, double viscosity, bool corrected) {
  corrected ? stress_pass<Dim, true>(store, cells, kernel, viscosity)
            : stress_pass<Dim, false>(store, cells, kernel, viscosity);
}

template <int Dim>
double remove_viscous_torque(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                             PieceRotation& work) {
  const auto everyone = [](std::size_t) { return true; };
  const auto mass = [&](std::size_t i) { return store.mass[i]; };
  const auto torque = [&](std::size_t i, const Vec<3>& r) {
    const Vec<Dim> internal =
        store.acceleration[i] - store.body_force[i] / store.density[i];
    return Vec<3>(store.mass[i] * r.cross(lift<Dim>(internal)));
  };
  const double largest = remove_piece_rotation<Dim>(store.position, store.owned, pieces, everyone,
                                                    mass, torque, store.acceleration, work);
  // work.moment now holds each piece's rotation s, so the added acceleration is s x r_i.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < store.owned; ++i) {
    const std::uint32_t p = pieces.piece(i);
    const Vec<3> added = work.moment[p].cross(lift<Dim>(store.position[i]) - work.centroid[p]);
    store.viscous_power[i] += store.mass[i] * lift<Dim>(store.velocity[i]).dot(added);
  }
  return largest;
}

template void viscous_stress<2>(ParticleStore<2>&, const CellList<2>&, const CubicSpline<2>&,
                                double, bool);
template void viscous_stress<3>(ParticleStore<3>&, const CellList<3>&, const CubicSpline<3>&,
                                double, bool);

template double remove_viscous_torque<2>(ParticleStore<2>&, const ConnectedPieces&,
                                          PieceRotation&);
template double remove_viscous_torque<3>(ParticleStore<3>&, const ConnectedPieces&,
                                          PieceRotation&);

}  // namespace meniscus
