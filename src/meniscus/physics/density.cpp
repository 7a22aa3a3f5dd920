#include "meniscus/physics/density.hpp"

namespace meniscus {

template <int Dim>
void summation_density(const ParticleStore<Dim>& store, const CellList<Dim>& cells,
                       const CubicSpline<Dim>& kernel, std::vector<double>& out) {
  const double w0 = kernel.value(0.0);
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const Vec<Dim> xi = store.position[i];
    double sum = store.mass[i] * w0;
    if (!store.surface[i]) {
      for (const std::uint32_t j : cells.neighbours(i)) {
        sum += store.mass[j] * kernel.value((xi - store.position[j]).norm());
      }
      out[i] = sum;  // Eq (1)
    } else {
      double shepard = store.mass[i] / store.density[i] * w0;
      for (const std::uint32_t j : cells.neighbours(i)) {
        const double w = kernel.value((xi - store.position[j]).norm());
        sum += store.mass[j] * w;
        shepard += store.mass[j] / store.density[j] * w;
      }
      out[i] = sum / shepard;  // Eq (2)
    }
  }
}

template void summation_density<2>(const ParticleStore<2>&, const CellList<2>&,
                                   const CubicSpline<2>&, std::vector<double>&);
template void summation_density<3>(const ParticleStore<3>&, const CellList<3>&,
                                   const CubicSpline<3>&, std::vector<double>&);

}  // namespace meniscus
