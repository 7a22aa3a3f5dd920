#include "meniscus/setup/body_fitted.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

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

template <int Dim>
std::vector<Vec<Dim>> layered_points(const Shape<Dim>& shape, double dx) {
  using std::numbers::pi;
  const Vec<Dim> semi = shape.half_extent();
  const double radius = std::pow(semi.prod(), 1.0 / Dim);
  std::vector<Vec<Dim>> points;
  if (radius < 0.5 * dx) return points;
  points.push_back(Vec<Dim>::Zero());
  // Layers k = 1..K at k dr, the outermost half a spacing inside the surface.
  const long layers = std::lround((radius - 0.5 * dx) / dx);
  if (layers < 1) return points;
  const double dr = (radius - 0.5 * dx) / static_cast<double>(layers);
  const Vec<Dim> stretch = semi / radius;
  for (long k = 1; k <= layers; ++k) {
    const double r = static_cast<double>(k) * dr;
    if constexpr (Dim == 2) {
      // Spaced dx along the ring, so that each particle carries the interface patch dx that
      // Eq 7's force per particle assumes; an even count, rings staggered by half a spacing:
      // symmetric about both axes.
      const long n = std::max(2L, 2 * std::lround(pi * r / dx));
      const double phase = (k % 2 == 0) ? 0.5 : 0.0;
      for (long j = 0; j < n; ++j) {
        const double t = 2.0 * pi * (static_cast<double>(j) + phase) / static_cast<double>(n);
        points.push_back(Vec<2>(r * std::cos(t), r * std::sin(t)).cwiseProduct(stretch));
      }
    } else {
      const long n = std::max(1L, std::lround(4.0 * pi * r * r / (dx * dx)));  // dx^2 each
      const double golden = pi * (3.0 - std::sqrt(5.0));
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
        points.push_back((r * (turn * unit)).cwiseProduct(stretch));
      }
    }
  }
  return points;
}

template std::vector<Vec<2>> layered_points<2>(const Shape<2>&, double);
template std::vector<Vec<3>> layered_points<3>(const Shape<3>&, double);
template std::vector<Vec<2>> relaxed_packing<2>(const Shape<2>&, double, int, PackingReport*);
template std::vector<Vec<3>> relaxed_packing<3>(const Shape<3>&, double, int, PackingReport*);

}  // namespace meniscus
