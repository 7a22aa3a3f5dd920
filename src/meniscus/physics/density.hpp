#pragma once
// Density by summation.
//   Eq (1)  rho_i = sum_j m_j W_ij                                (interior particles)
//   Eq (2)  rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij      (surface particles)
// The sums include j = i. In Eq (2) rho_j are the densities of the previous evaluation (the
// `density` field on entry): they are the only ones known for every neighbour when the sum is
// taken, and on a lattice at rest they make the surface density exactly rho0.
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Writes the new density of each owned particle into `out` (size >= owned); `store.density` is
// read, not written, so the caller swaps when every particle is done.
template <int Dim>
void summation_density(const ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, std::vector<double>& out);

}  // namespace meniscus
