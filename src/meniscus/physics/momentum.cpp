#include "meniscus/physics/momentum.hpp"

namespace meniscus {
namespace {

template <int Dim, bool kViscous, bool kContinuity>
void momentum_pass(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                   const CubicSpline<Dim>& kernel, double epsilon, double diffusion) {
  const std::size_t owned = store.owned;
  // delta h c Laplacian(rho), the Laplacian in Brookshaw's form 2 sum_j V_j (rho_i - rho_j)
  // (x_ij . grad W_ij) / r^2: only density differences enter, so a uniform density (the
  // Laplace pressure's) is left alone even where the kernel is cut by the surface.
  const double diffusion_scale = 2.0 * diffusion;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xi = store.position[i];
    const Vec<Dim> vi = store.velocity[i];
    const double p_term_i = store.pressure_term[i];
    Mat<Dim> tau_term_i;
    if constexpr (kViscous) tau_term_i = store.stress[i] * store.inv_density2[i];
    Vec<Dim> accel = Vec<Dim>::Zero();
    Vec<Dim> xsph = Vec<Dim>::Zero();
    double density_rate = 0.0;
    double density_laplacian = 0.0;
    const double rho_i = store.density[i];
    for (const std::uint32_t j : cells.neighbours(i)) {
      const Vec<Dim> x_ij = xi - store.position[j];
      const double r = x_ij.norm();
      const auto w = kernel.value_and_derivative_over_r(r);
      const Vec<Dim> grad_w = x_ij * w.derivative_over_r;
      const double m_j = store.mass[j];
      accel -= (m_j * (p_term_i + store.pressure_term[j])) * grad_w;
      if constexpr (kViscous) {
        accel += m_j * ((tau_term_i + store.stress[j] * store.inv_density2[j]) * grad_w);
      }
      const Vec<Dim> v_ij = vi - store.velocity[j];
      xsph += (store.volume[j] * w.value) * v_ij;
      if constexpr (kContinuity) {
        density_rate += m_j * v_ij.dot(grad_w);
        density_laplacian += store.volume[j] * (rho_i - store.density[j]) * w.derivative_over_r;
      }
    }
    if constexpr (kContinuity) {
      store.density_rate[i] = density_rate + diffusion_scale * density_laplacian;
    }
    store.acceleration[i] = accel + store.body_force[i] / store.density[i];
    store.position_rate[i] = vi - epsilon * xsph;
  }
}

}  // namespace

template <int Dim>
void momentum_and_xsph(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, const SphParams& params) {
  const double eps = params.xsph_epsilon;
  const double diffusion = params.density_diffusion * params.smoothing_length * params.sound_speed;
  if (params.viscosity > 0.0) {
    params.continuity ? momentum_pass<Dim, true, true>(store, cells, kernel, eps, diffusion)
                      : momentum_pass<Dim, true, false>(store, cells, kernel, eps, diffusion);
  } else {
    params.continuity ? momentum_pass<Dim, false, true>(store, cells, kernel, eps, diffusion)
                      : momentum_pass<Dim, false, false>(store, cells, kernel, eps, diffusion);
  }
}

template void momentum_and_xsph<2>(ParticleStore<2>&, const CellList<2>&, const CubicSpline<2>&,
                                   const SphParams&);
template void momentum_and_xsph<3>(ParticleStore<3>&, const CellList<3>&, const CubicSpline<3>&,
                                   const SphParams&);

}  // namespace meniscus
