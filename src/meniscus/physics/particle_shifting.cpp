#include "meniscus/physics/particle_shifting.hpp"

#include <algorithm>
#include <cmath>

namespace meniscus {

template <int Dim>
double shift_particles(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, double coefficient,
                       std::vector<Vec<Dim>>& shift) {
  const std::size_t owned = store.owned;
  shift.resize(owned);
  const double h = kernel.smoothing_length();
  const double scale = coefficient * h * h;
  const double support = kernel.support_radius();
  double largest2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest2)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xi = store.position[i];
    Vec<Dim> grad_c = Vec<Dim>::Zero();
    Vec<Dim> surface_normal = Vec<Dim>::Zero();
    for (const std::uint32_t j : cells.neighbours(i)) {
      const Vec<Dim> x_ij = xi - store.position[j];
      const double r = x_ij.norm();
      if (r >= support) continue;
      const auto w = kernel.value_and_derivative_over_r(r);
      grad_c += (store.volume[j] * w.derivative_over_r) * x_ij;
      if (store.surface[j]) surface_normal += w.value * store.normal[j];
    }
    if (store.surface[i]) surface_normal = store.normal[i];
    Vec<Dim> dr = -scale * grad_c;
    const double len = surface_normal.norm();
    if (len > 0.0) {
      const Vec<Dim> n = surface_normal / len;
      dr -= dr.dot(n) * n;  // along the surface only
    }
    shift[i] = dr;
    largest2 = std::max(largest2, dr.squaredNorm());
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) store.position[i] += shift[i];
  return std::sqrt(largest2);
}

template <int Dim>
double remove_shift_rotation(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                             const std::vector<Vec<Dim>>& shift, PieceRotation& work) {
  const auto all = [](std::size_t) { return true; };
  const auto mass = [&](std::size_t i) { return store.mass[i]; };
  const auto angular_gain = [&](std::size_t i, const Vec<3>&) {
    return Vec<3>(store.mass[i] * lift<Dim>(shift[i]).cross(lift<Dim>(store.velocity[i])));
  };
  return remove_piece_rotation<Dim>(store.position, store.owned, pieces, all, mass,
                                    angular_gain, store.velocity, work);
}

template double shift_particles<2>(ParticleStore<2>&, const CellList<2>&, const CubicSpline<2>&,
                                   double, std::vector<Vec<2>>&);
template double shift_particles<3>(ParticleStore<3>&, const CellList<3>&, const CubicSpline<3>&,
                                   double, std::vector<Vec<3>>&);

template double remove_shift_rotation<2>(ParticleStore<2>&, const ConnectedPieces&,
                                         const std::vector<Vec<2>>&, PieceRotation&);
template double remove_shift_rotation<3>(ParticleStore<3>&, const ConnectedPieces&,
                                         const std::vector<Vec<3>>&, PieceRotation&);

}  // namespace meniscus
