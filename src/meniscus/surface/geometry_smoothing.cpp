#include "meniscus/surface/geometry_smoothing.hpp"

namespace meniscus {

template <int Dim>
void smooth_surface_geometry(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                             const CubicSpline<Dim>& kernel, int passes,
                             std::vector<double>& curvature_scratch,
                             std::vector<Vec<Dim>>& normal_scratch) {
  const std::size_t owned = store.owned;
  curvature_scratch.resize(owned);
  normal_scratch.resize(owned);
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double w0 = kernel.value(0.0);
  for (int pass = 0; pass < passes; ++pass) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < owned; ++i) {
      if (!store.surface[i]) continue;
      const Vec<Dim>& ni = store.normal[i];
      double wsum = w0, ksum = w0 * store.curvature[i];
      Vec<Dim> nsum = w0 * ni;
      for (const std::uint32_t j : cells.neighbours(i)) {
        if (!store.surface[j] || ni.dot(store.normal[j]) <= 0.5) continue;
        const double r2 = (store.position[i] - store.position[j]).squaredNorm();
        if (r2 >= support2) continue;
        const double w = kernel.value(std::sqrt(r2));
        wsum += w;
        ksum += w * store.curvature[j];
        nsum += w * store.normal[j];
      }
      curvature_scratch[i] = ksum / wsum;
      const double len = nsum.norm();
      normal_scratch[i] = len > 0.0 ? Vec<Dim>(nsum / len) : ni;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < owned; ++i) {
      if (!store.surface[i]) continue;
      store.curvature[i] = curvature_scratch[i];
      store.normal[i] = normal_scratch[i];
    }
  }
}

template void smooth_surface_geometry<2>(ParticleStore<2>&, const CellList<2>&,
                                         const CubicSpline<2>&, int, std::vector<double>&,
                                         std::vector<Vec<2>>&);
template void smooth_surface_geometry<3>(ParticleStore<3>&, const CellList<3>&,
                                         const CubicSpline<3>&, int, std::vector<double>&,
                                         std::vector<Vec<3>>&);

}  // namespace meniscus
