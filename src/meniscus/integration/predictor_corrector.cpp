#include "meniscus/integration/predictor_corrector.hpp"

namespace meniscus {

template <int Dim>
void predict_half_step(ParticleStore<Dim>& store, double dt, bool integrate_density) {
  const double half = 0.5 * dt;
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    store.position0[i] = store.position[i];
    store.velocity0[i] = store.velocity[i];
    store.position[i] = store.position0[i] + half * store.position_rate[i];
    store.velocity[i] = store.velocity0[i] + half * store.acceleration[i];
    if (integrate_density) {
      store.density0[i] = store.density[i];
      store.density[i] = store.density0[i] + half * store.density_rate[i];
    }
  }
}

template <int Dim>
void correct_full_step(ParticleStore<Dim>& store, double dt, bool integrate_density) {
  const double half = 0.5 * dt;
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xsph_correction = store.position_rate[i] - store.velocity[i];
    const Vec<Dim> v_half = store.velocity0[i] + half * store.acceleration[i];
    store.position[i] = store.position0[i] + dt * (v_half + xsph_correction);
    store.velocity[i] = store.velocity0[i] + dt * store.acceleration[i];
    if (integrate_density) store.density[i] = store.density0[i] + dt * store.density_rate[i];
  }
}

template void predict_half_step<2>(ParticleStore<2>&, double, bool);
template void predict_half_step<3>(ParticleStore<3>&, double, bool);
template void correct_full_step<2>(ParticleStore<2>&, double, bool);
template void correct_full_step<3>(ParticleStore<3>&, double, bool);

}  // namespace meniscus
