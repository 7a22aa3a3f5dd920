#pragma once
// Eq (6): viscous stress tensor of a Newtonian fluid,
//   tau_i = mu (grad v + grad v^T - 2/3 (div v) I), with the SPH gradient
//   grad v_i = - sum_j (m_j / rho_j) v_ij (x) grad_i W_ij,   v_ij = v_i - v_j.
#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Writes store.stress for the owned particles. Reads volume (m / rho) of all particles.
template <int Dim>
void viscous_stress(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    const CubicSpline<Dim>& kernel, double viscosity);

}  // namespace meniscus
