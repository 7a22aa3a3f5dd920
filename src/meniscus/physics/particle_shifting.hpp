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
// is unaffected; with the summation density (Eq 1) the density follows the positions.
#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Shifts the owned particles' positions in place; `shift` is scratch (one vector per particle).
// Returns the largest shift (m).
template <int Dim>
double shift_particles(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, double coefficient,
                       std::vector<Vec<Dim>>& shift);

}  // namespace meniscus
