#pragma once
// Smoothing of the reconstructed geometry along the surface. The paper's fits interpolate
// (3 points in 2D, a narrow MLS in 3D), so they pass the particles' disorder on to the curvature
// amplified by about 2.4 sigma_x / dx^2 (docs/validation.md): on a running drop the curvature of
// neighbouring surface particles scatters by tens of percent, and that scatter is a tangential
// and normal force noise that drives spurious currents. One pass replaces each surface
// particle's curvature and normal by their kernel-weighted (Shepard) averages over itself and
// its surface neighbours on the same side (n_i . n_j > 1/2, so the two faces of a thin sheet
// are not mixed). A constant curvature is kept exactly; a smoothly varying one is changed at
// second order in the stencil width, (2h)^2 kappa''. Off by default ([surface] smoothing = 0
// gives the paper's method); the cases say which they use.
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

template <int Dim>
void smooth_surface_geometry(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                             const CubicSpline<Dim>& kernel, int passes,
                             std::vector<double>& curvature_scratch,
                             std::vector<Vec<Dim>>& normal_scratch);

}  // namespace meniscus
