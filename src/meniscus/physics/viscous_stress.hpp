#pragma once
// Eq (6): viscous stress tensor of a Newtonian fluid,
//   tau_i = mu (grad v + grad v^T - 2/3 (div v) I), with the SPH gradient
//   grad v_i = - sum_j (m_j / rho_j) v_ij (x) grad_i W_ij,   v_ij = v_i - v_j.
// With `corrected`, the gradient is renormalised (Bonet & Lok 1999): grad W_ij is multiplied by
// the inverse of -sum_j V_j x_ij (x) grad W_ij, which is the identity in a full kernel support
// and about half of it on the free surface, where the plain gradient sees only part of the
// velocity difference and the stress (and the dissipation) comes out too small.
#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Writes store.stress for the owned particles. Reads volume (m / rho) of all particles.
template <int Dim>
void viscous_stress(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    const CubicSpline<Dim>& kernel, double viscosity, bool corrected = false);

}  // namespace meniscus
