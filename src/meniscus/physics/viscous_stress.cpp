#include "meniscus/physics/viscous_stress.hpp"

namespace meniscus {

template <int Dim>
void viscous_stress(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    const CubicSpline<Dim>& kernel, double viscosity) {
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xi = store.position[i];
    const Vec<Dim> vi = store.velocity[i];
    Mat<Dim> grad_v = Mat<Dim>::Zero();  // -(grad v)_ab accumulated as sum V_j v_ij,a dW_b
    for (const std::uint32_t j : cells.neighbours(i)) {
      const Vec<Dim> grad_w = kernel.gradient(xi - store.position[j]);
      grad_v.noalias() += (store.volume[j] * (vi - store.velocity[j])) * grad_w.transpose();
    }
    const double divergence = -grad_v.trace();
    store.stress[i] = -viscosity * (grad_v + grad_v.transpose()) -
                      (2.0 / 3.0) * viscosity * divergence * Mat<Dim>::Identity();
  }
}

template void viscous_stress<2>(ParticleStore<2>&, const CellList<2>&, const CubicSpline<2>&,
                                double);
template void viscous_stress<3>(ParticleStore<3>&, const CellList<3>&, const CubicSpline<3>&,
                                double);

}  // namespace meniscus
