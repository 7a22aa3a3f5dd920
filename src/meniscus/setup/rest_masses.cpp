#include "meniscus/setup/rest_masses.hpp"

#include <algorithm>
#include <cmath>

#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/density.hpp"

namespace meniscus {

template <int Dim>
RestMassesResult set_target_masses(ParticleStore<Dim>& store, double smoothing_length,
                                   const std::vector<double>& target,
                                   const std::vector<std::uint8_t>& adjustable, double tolerance,
                                   int max_iterations) {
  const CubicSpline<Dim> kernel(smoothing_length);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, kernel.support_radius());
  // Plain summation for the solve: the flags only matter for Eq 2.
  const std::vector<std::uint8_t> flags = store.surface;
  std::fill(store.surface.begin(), store.surface.end(), 0);
  std::vector<double> rho(store.size());
  DensityWorkspace work;
  RestMassesResult result;
  for (result.iterations = 1; result.iterations <= max_iterations; ++result.iterations) {
    summation_density(store, cells, kernel, rho, work);
    double worst = 0.0;
    for (std::size_t i = 0; i < store.owned; ++i) {
      if (adjustable[i]) worst = std::max(worst, std::abs(rho[i] / target[i] - 1.0));
    }
    result.max_density_error = worst;
    if (worst <= tolerance) break;
    for (std::size_t i = 0; i < store.owned; ++i) {
      if (adjustable[i]) store.mass[i] *= target[i] / rho[i];
    }
  }
  result.iterations = std::min(result.iterations, max_iterations);
  store.surface = flags;
  std::copy(rho.begin(), rho.begin() + static_cast<long>(store.owned), store.density.begin());
  return result;
}

template <int Dim>
RestMassesResult set_rest_masses(ParticleStore<Dim>& store, double smoothing_length,
                                 double rest_density, double tolerance, int max_iterations) {
  const std::vector<double> target(store.owned, rest_density);
  const std::vector<std::uint8_t> all(store.owned, 1);
  RestMassesResult result =
      set_target_masses(store, smoothing_length, target, all, tolerance, max_iterations);
  std::fill(store.density.begin(), store.density.begin() + static_cast<long>(store.owned),
            rest_density);
  return result;
}

template RestMassesResult set_rest_masses<2>(ParticleStore<2>&, double, double, double, int);
template RestMassesResult set_rest_masses<3>(ParticleStore<3>&, double, double, double, int);
template RestMassesResult set_target_masses<2>(ParticleStore<2>&, double, const std::vector<double>&,
                                               const std::vector<std::uint8_t>&, double, int);
template RestMassesResult set_target_masses<3>(ParticleStore<3>&, double, const std::vector<double>&,
                                               const std::vector<std::uint8_t>&, double, int);
}  // namespace meniscus
