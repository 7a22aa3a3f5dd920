#include "meniscus/setup/body_fitted.hpp"

#include <cmath>

#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/particle_shifting.hpp"
#include "meniscus/setup/fill.hpp"

namespace meniscus {
namespace {

// The shifting coefficient of the packing sweeps: large enough to even the staircase in a few
// hundred sweeps (a shift of ~A h^2 |grad C| ~ 0.05 h per sweep where the spacing is uneven),
// small enough not to overshoot.
constexpr double kPackingShift = 0.1;

}  // namespace

template <int Dim>
std::vector<Vec<Dim>> relaxed_packing(const Shape<Dim>& shape, double dx, int sweeps,
                                      PackingReport* report) {
  const Vec<Dim> semi = shape.half_extent();
  const double radius = std::pow(semi.prod(), 1.0 / Dim);
  const Shape<Dim> ball(ShapeKind::kEllipsoid, Vec<Dim>::Zero(), Vec<Dim>::Constant(radius),
                        Shape<Dim>::kTolerance * dx);
  ParticleStore<Dim> store;
  for (const Vec<Dim>& d : lattice_offsets(ball, dx)) {
    store.add(d, Vec<Dim>::Zero(), 1.0, 1.0, 0);
  }
  const double layer = radius - 0.5 * dx;  // where the outer layer is held
  const CubicSpline<Dim> kernel(dx);
  CellList<Dim> cells;
  std::vector<Vec<Dim>> shift;
  const double volume = std::pow(dx, Dim);
  std::fill(store.volume.begin(), store.volume.end(), volume);
  auto hold_outer_layer = [&]() {
    for (std::size_t i = 0; i < store.owned; ++i) {
      const double r = store.position[i].norm();
      store.surface[i] = r > radius - dx ? 1 : 0;
      store.normal[i] = r > 0.0 ? Vec<Dim>(store.position[i] / r) : Vec<Dim>::Zero();
      if (store.surface[i]) store.position[i] = layer * store.normal[i];
    }
  };
  hold_outer_layer();
  PackingReport r;
  for (int s = 0; s < sweeps; ++s) {
    cells.build(store.position, store.owned, kernel.support_radius());
    r.last_max_shift = shift_particles(store, cells, kernel, kPackingShift, shift);
    hold_outer_layer();
    r.sweeps = s + 1;
  }
  if (report) *report = r;
  std::vector<Vec<Dim>> points;
  points.reserve(store.owned);
  const Vec<Dim> stretch = semi / radius;
  for (std::size_t i = 0; i < store.owned; ++i) points.push_back(store.position[i].cwiseProduct(stretch));
  return points;
}

template std::vector<Vec<2>> relaxed_packing<2>(const Shape<2>&, double, int, PackingReport*);
template std::vector<Vec<3>> relaxed_packing<3>(const Shape<3>&, double, int, PackingReport*);

}  // namespace meniscus
