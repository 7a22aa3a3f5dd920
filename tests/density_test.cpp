// Summation density (Eq 1) in the interior and its Shepard-normalised form (Eq 2) on the surface.
#include <gtest/gtest.h>

#include "meniscus/physics/density.hpp"
#include "test_support.hpp"

namespace meniscus {
namespace {

template <int Dim>
struct DensityResult {
  double interior_max_error = 0.0;  // relative, particles farther than 2h from the rim
  double surface_shepard_min = 1e300, surface_shepard_max = 0.0;
  double surface_plain_mean = 0.0;
};

template <int Dim>
DensityResult<Dim> measure(double radius_in_dx, int shepard_iterations, ShepardScheme scheme) {
  const double dx = 1e-3, rho0 = 1000.0;
  auto store = testing::lattice_drop<Dim>(dx, radius_in_dx, rho0);
  const CubicSpline<Dim> kernel(dx);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, kernel.support_radius());
  std::vector<double> out(store.size());
  DensityWorkspace work;
  const ShepardControl control{scheme};
  DensityResult<Dim> r;
  // Plain summation everywhere first.
  std::vector<std::uint8_t> flags = store.surface;
  std::size_t surface_count = 0;
  std::fill(store.surface.begin(), store.surface.end(), 0);
  summation_density(store, cells, kernel, out, work, control);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const double rim = radius_in_dx - store.position[i].norm() / dx;
    if (rim > 2.0) r.interior_max_error = std::max(r.interior_max_error, std::abs(out[i] / rho0 - 1));
    if (flags[i]) {
      r.surface_plain_mean += out[i] / rho0;
      ++surface_count;
    }
  }
  r.surface_plain_mean /= static_cast<double>(surface_count);
  // Shepard on the flagged outer layer, iterated: each evaluation uses the previous densities.
  store.surface = flags;
  for (int it = 0; it < shepard_iterations; ++it) {
    summation_density(store, cells, kernel, out, work, control);
    store.density = out;
  }
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (!flags[i]) continue;
    r.surface_shepard_min = std::min(r.surface_shepard_min, out[i] / rho0);
    r.surface_shepard_max = std::max(r.surface_shepard_max, out[i] / rho0);
  }
  return r;
}

template <int Dim>
void expect_density_properties(double radius_in_dx) {
  struct Run {
    ShepardScheme scheme;
    int evaluations;
    const char* name;
  };
  for (const Run run : {Run{ShepardScheme::kLagged, 1, "lagged, 1 evaluation"},
                        Run{ShepardScheme::kLagged, 20, "lagged, 20 evaluations"},
                        Run{ShepardScheme::kConverged, 1, "converged"}}) {
    const auto r = measure<Dim>(radius_in_dx, run.evaluations, run.scheme);
    EXPECT_LT(r.interior_max_error, 1e-3);
    EXPECT_GT(r.surface_shepard_min, 0.98) << run.name;
    EXPECT_LT(r.surface_shepard_max, 1.02) << run.name;
    EXPECT_LT(r.surface_plain_mean, 0.85);  // plain summation is far lower on the rim
    std::printf("%dD interior error %.2e, surface Shepard [%.4f, %.4f] (%s), plain mean %.3f\n", Dim,
                r.interior_max_error, r.surface_shepard_min, r.surface_shepard_max, run.name,
                r.surface_plain_mean);
  }
}

TEST(Density, InteriorAndShepardSurface2D) { expect_density_properties<2>(12.0); }
TEST(Density, InteriorAndShepardSurface3D) { expect_density_properties<3>(7.0); }

}  // namespace
}  // namespace meniscus
