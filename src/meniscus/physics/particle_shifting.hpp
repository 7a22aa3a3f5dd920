#pragma once
// Particle shifting (after Xu, Stansby & Laurence 2009; Lind et al. 2012), an addition to the
// paper's method for stability. The surface force of Eq 7 acts on one layer and its curvature
// comes from interpolating fits, so it carries a noise of about 1 % of sigma kappa even on a
// smooth drop; that noise does work, nothing in the scheme removes the disorder it makes, and
// after a few tens of milliseconds particles come closer than 2h/3, where the cubic spline's
// repulsion fails (pairing), holes open, and the run blows up (docs/validation.md).
//
// After each step every particle is moved (its velocity unchanged) by
//   dr_i = -A h^2 grad C_i,   grad C_i = sum_j V_j grad_i W_ij,
// down the gradient of the particle concentration, which evens out the spacing. Near the free
// surface grad C is dominated by the missing neighbours outside, so there the normal component
// is removed: surface particles and interior particles with surface neighbours move only along
// the surface (n from the reconstruction; for interior particles the kernel-weighted mean
// normal of their surface neighbours). Shifting does not change velocities, so linear momentum
// is unaffected (angular momentum is not: see remove_shift_rotation); with the summation
// density (Eq 1) the density follows the positions.
#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/connected_pieces.hpp"
#include "meniscus/physics/piece_rotation.hpp"

namespace meniscus {

// Shifts the owned particles' positions in place; `shift` is scratch (one vector per particle).
// Returns the largest shift (m).
template <int Dim>
double shift_particles(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, double coefficient,
                       std::vector<Vec<Dim>>& shift);

// The shift's angular momentum ([discretization] shifting_correction = "per_piece_angular").
// Moving particle i by dr_i with its velocity kept changes its piece's angular momentum by
//   dL = sum_i m_i dr_i x v_i,
// which no torque pays for: in the 2D off-centre collision it gained 2.3 % of L0 by 30 ms,
// against 0.07 % with shifting off (docs/validation.md). dL is removed by a rigid rotation of
// the piece's velocities about its centre of mass (piece_rotation.hpp, weights m_i): linear
// momentum unchanged, angular momentum kept to round-off. Call right after shift_particles
// with its `shift`, the pieces labelled on the lists it used. Returns the largest |dL| removed.
template <int Dim>
double remove_shift_rotation(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                             const std::vector<Vec<Dim>>& shift, PieceRotation& work);

}  // namespace meniscus
