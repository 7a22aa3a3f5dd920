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
#include "meniscus/physics/connected_pieces.hpp"
#include "meniscus/physics/piece_rotation.hpp"

namespace meniscus {

// Writes store.stress for the owned particles. Reads volume (m / rho) of all particles.
template <int Dim>
void viscous_stress(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    const CubicSpline<Dim>& kernel, double viscosity, bool corrected = false);

// The pair forces of Eq 6, m_i m_j (tau_i / rho_i^2 + tau_j / rho_j^2) grad_i W_ij, are
// antisymmetric, so they keep the linear momentum, but they are not along x_ij, so they exert a
// net torque on a piece of fluid, which the continuum's symmetric stress on an isolated body
// does not (the off-centre 2D collision's angular momentum drifts by 0.14 % with it, by 2e-6
// with no viscosity). Eq 3's pressure pairs are central and exert none. This removes, from each
// connected piece, the net torque of the particles' internal forces, m_i (a_i - f_i / rho_i)
// with f the surface force (which has its own correction), by a rigid rotation of the
// accelerations (piece_rotation.hpp), and adds the power of that rotation to
// store.viscous_power, whose term it corrects. Call after momentum_and_xsph. Returns the
// largest net torque removed.
template <int Dim>
double remove_viscous_torque(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                             PieceRotation& work);

}  // namespace meniscus
