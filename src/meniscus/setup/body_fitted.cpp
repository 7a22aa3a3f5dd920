#include "meniscus/setup/body_fitted.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/fibonacci_sphere.hpp"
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
  const Shape<Dim> body(ShapeKind::kEllipsoid, Vec<Dim>::Zero(), semi, Shape<Dim>::kTolerance * dx);
  ParticleStore<Dim> store;
  for (const Vec<Dim>& d : lattice_offsets(body, dx)) store.add(d, Vec<Dim>::Zero(), 1.0, 1.0, 0);
  // The outer layer is held on the ellipsoid half a spacing inside the surface (semi-axes
  // a - dx/2); particles outside the one a whole spacing inside (a - dx) belong to it.
  const Vec<Dim> layer = semi.array() - 0.5 * dx;
  const Vec<Dim> inner = semi.array() - dx;
  const CubicSpline<Dim> kernel(dx);
  CellList<Dim> cells;
  std::vector<Vec<Dim>> shift;
  std::fill(store.volume.begin(), store.volume.end(), std::pow(dx, Dim));
  auto hold_outer_layer = [&]() {
    for (std::size_t i = 0; i < store.owned; ++i) {
      const Vec<Dim>& x = store.position[i];
      const double level = x.cwiseQuotient(inner).norm();
      store.surface[i] = level > 1.0 ? 1 : 0;
      // Radial projection onto the layer ellipsoid, and its normal there (grad of the level).
      const double on_layer = x.cwiseQuotient(layer).norm();
      const Vec<Dim> held = on_layer > 0.0 ? Vec<Dim>(x / on_layer) : x;
      const Vec<Dim> grad = held.cwiseQuotient(layer.cwiseProduct(layer));
      store.normal[i] = grad.norm() > 0.0 ? Vec<Dim>(grad.normalized()) : Vec<Dim>::Zero();
      if (store.surface[i]) store.position[i] = held;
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
  return std::vector<Vec<Dim>>(store.position.begin(), store.position.begin() + store.owned);
}

namespace {

// Appends layer k (k >= 1) of the circle / sphere at radius r, unstretched: points a spacing dx
// apart along it, so that each outer particle carries the interface patch dx^(Dim-1) that
// Eq 7's force per particle assumes.
template <int Dim>
void append_layer(std::vector<Vec<Dim>>& points, long k, double r, double dx) {
  using std::numbers::pi;
  if constexpr (Dim == 2) {
    // An even count, rings staggered by half a spacing: symmetric about both axes.
    const long n = std::max(2L, 2 * std::lround(pi * r / dx));
    const double phase = (k % 2 == 0) ? 0.5 : 0.0;
    for (long j = 0; j < n; ++j) {
      const double t = 2.0 * pi * (static_cast<double>(j) + phase) / static_cast<double>(n);
      points.push_back(Vec<2>(r * std::cos(t), r * std::sin(t)));
    }
  } else {
    const long n = std::max(1L, std::lround(4.0 * pi * r * r / (dx * dx)));  // dx^2 each
    const double golden = kGoldenAngle;
    // A different orientation per shell, so that poles and seams do not line up radially.
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(static_cast<double>(k) * golden, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(static_cast<double>(k), Eigen::Vector3d(1, 1, 0).normalized()))
            .toRotationMatrix();
    for (long j = 0; j < n; ++j) {
      const double z = 1.0 - (2.0 * static_cast<double>(j) + 1.0) / static_cast<double>(n);
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = static_cast<double>(j) * golden;
      const Vec<3> unit(rho * std::cos(phi), rho * std::sin(phi), z);
      points.push_back(r * (turn * unit));
    }
  }
}

// The layer count K and spacing dr of the equal-volume circle / sphere of radius R: layers at
// k dr, k = 1..K, the outermost half a spacing inside the surface.
struct LayerPlan {
  long layers = 0;
  double dr = 0.0;
};
inline LayerPlan plan_layers(double radius, double dx) {
  LayerPlan p;
  p.layers = std::lround((radius - 0.5 * dx) / dx);
  if (p.layers >= 1) p.dr = (radius - 0.5 * dx) / static_cast<double>(p.layers);
  return p;
}

}  // namespace

template <int Dim>
std::vector<Vec<Dim>> layered_points(const Shape<Dim>& shape, double dx) {
  const Vec<Dim> semi = shape.half_extent();
  const double radius = std::pow(semi.prod(), 1.0 / Dim);
  std::vector<Vec<Dim>> points;
  if (radius < 0.5 * dx) return points;
  points.push_back(Vec<Dim>::Zero());
  const LayerPlan plan = plan_layers(radius, dx);
  for (long k = 1; k <= plan.layers; ++k) {
    append_layer<Dim>(points, k, static_cast<double>(k) * plan.dr, dx);
  }
  const Vec<Dim> stretch = semi / radius;
  for (Vec<Dim>& x : points) x = x.cwiseProduct(stretch);
  return points;
}

template <int Dim>
std::vector<Vec<Dim>> ringed_packing(const Shape<Dim>& shape, double dx, int rings, int sweeps,
                                     PackingReport* report) {
  const Vec<Dim> semi = shape.half_extent();
  const double radius = std::pow(semi.prod(), 1.0 / Dim);
  const LayerPlan plan = plan_layers(radius, dx);
  if (radius < 0.5 * dx || plan.layers <= rings) return layered_points(shape, dx);
  // The outer layers, held where they are; the core is the clipped lattice of the circle /
  // sphere that ends half a layer spacing inside the innermost of them, its spacing chosen so
  // that a core particle has the volume of a layer particle, dx^(Dim-1) dr (dr is not dx).
  std::vector<Vec<Dim>> held;
  for (long k = plan.layers - rings + 1; k <= plan.layers; ++k) {
    append_layer<Dim>(held, k, static_cast<double>(k) * plan.dr, dx);
  }
  const double core_radius = (static_cast<double>(plan.layers - rings) + 0.5) * plan.dr;
  const double spacing = std::pow(std::pow(dx, Dim - 1) * plan.dr, 1.0 / Dim);
  // A small ball's clipped lattice holds a few per cent more or fewer points than its volume
  // over spacing^Dim; the clipping radius nearest that count within a quarter spacing is taken.
  const Shape<Dim> core(ShapeKind::kEllipsoid, Vec<Dim>::Zero(), Vec<Dim>::Constant(core_radius), 0.0);
  const double wanted = core.volume() / std::pow(spacing, Dim);
  std::vector<Vec<Dim>> core_points;
  double best = std::numeric_limits<double>::infinity();
  for (int step = 0; step <= 10; ++step) {
    // 0, -0.05, +0.05, -0.1, ... +0.25 spacings.
    const double delta =
        (step % 2 == 0 ? 1.0 : -1.0) * 0.05 * static_cast<double>((step + 1) / 2) * spacing;
    const Shape<Dim> clip(ShapeKind::kEllipsoid, Vec<Dim>::Zero(),
                          Vec<Dim>::Constant(core_radius + delta), Shape<Dim>::kTolerance * dx);
    std::vector<Vec<Dim>> points = lattice_offsets(clip, spacing);
    const double miss = std::abs(static_cast<double>(points.size()) - wanted);
    if (miss < best) {
      best = miss;
      core_points = std::move(points);
    }
  }
  ParticleStore<Dim> store;
  for (const Vec<Dim>& d : held) store.add(d, Vec<Dim>::Zero(), 1.0, 1.0, 0);
  for (const Vec<Dim>& d : core_points) store.add(d, Vec<Dim>::Zero(), 1.0, 1.0, 0);
  std::fill(store.volume.begin(), store.volume.end(), std::pow(spacing, Dim));
  // No particle is flagged surface: the core is surrounded by the held layers, so its
  // neighbourhoods are complete and it moves freely down the concentration gradient.
  const CubicSpline<Dim> kernel(dx);
  CellList<Dim> cells;
  std::vector<Vec<Dim>> shift;
  PackingReport r;
  for (int s = 0; s < sweeps; ++s) {
    cells.build(store.position, store.owned, kernel.support_radius());
    shift_particles(store, cells, kernel, kPackingShift, shift);
    double largest = 0.0;
    for (std::size_t i = 0; i < store.owned; ++i) {
      if (i < held.size()) {
        store.position[i] = held[i];
      } else {
        largest = std::max(largest, shift[i].norm());
      }
    }
    r.last_max_shift = largest;
    r.sweeps = s + 1;
  }
  if (report) *report = r;
  const Vec<Dim> stretch = semi / radius;
  std::vector<Vec<Dim>> points;
  points.reserve(store.owned);
  for (std::size_t i = 0; i < store.owned; ++i) points.push_back(store.position[i].cwiseProduct(stretch));
  return points;
}

template std::vector<Vec<2>> layered_points<2>(const Shape<2>&, double);
template std::vector<Vec<3>> layered_points<3>(const Shape<3>&, double);
template std::vector<Vec<2>> relaxed_packing<2>(const Shape<2>&, double, int, PackingReport*);
template std::vector<Vec<3>> relaxed_packing<3>(const Shape<3>&, double, int, PackingReport*);
template std::vector<Vec<2>> ringed_packing<2>(const Shape<2>&, double, int, int, PackingReport*);
template std::vector<Vec<3>> ringed_packing<3>(const Shape<3>&, double, int, int, PackingReport*);

}  // namespace meniscus
