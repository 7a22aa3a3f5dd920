#include "meniscus/physics/surface_force.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/ordered_sum.hpp"

namespace meniscus {

template <int Dim>
void surface_tension_force(ParticleStore<Dim>& store, double surface_tension, double spacing) {
  const std::size_t owned = store.owned;
  const double patch = std::pow(spacing, Dim - 1);  // interface area per surface particle
  const double scale = -surface_tension * patch;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    store.body_force[i] = store.surface[i]
                              ? Vec<Dim>(scale / store.volume[i] *
                                         store.curvature[i] * store.normal[i])
                              : Vec<Dim>::Zero();
  }
}

namespace {

// The surface-particle number density sum_j W_{dim-1}(r_ij) of a regular arrangement of spacing
// s (a row in 2D, a square grid in 3D: the layered fill's rings), tabulated for s / h in
// [kLow, 2): strictly decreasing there, so a measured density gives back the spacing.
template <int Dim>
class SpacingFromSurfaceDensity {
 public:
  static constexpr double kLow = 0.5, kHigh = kMeasuredSpacingMax;
  static constexpr int kSamples = 600;

  SpacingFromSurfaceDensity() {
    const CubicSpline<Dim - 1> w(1.0);
    for (int k = 0; k <= kSamples; ++k) {
      const double s = kLow + (kHigh - kLow) * k / kSamples;
      double sum = 0.0;
      for (int a = -4; a <= 4; ++a) {
        if constexpr (Dim == 2) {
          sum += w.value(std::abs(a) * s);
        } else {
          for (int b = -4; b <= 4; ++b) sum += w.value(std::hypot(a, b) * s);
        }
      }
      density_[k] = sum;
    }
  }

  // Spacing / h for a density (times h^(dim-1)); clamped to the table's range.
  double spacing(double density) const {
    if (density >= density_[0]) return kLow;
    if (density <= density_[kSamples]) return kHigh;
    int lo = 0, hi = kSamples;  // density_[lo] > density >= density_[hi]
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (density_[mid] > density ? lo : hi) = mid;
    }
    const double t = (density_[lo] - density) / (density_[lo] - density_[hi]);
    return kLow + (kHigh - kLow) * (lo + t) / kSamples;
  }

 private:
  std::array<double, kSamples + 1> density_{};
};

// The interface patch s_i^(dim-1) surface particle i carries, from the number density of the
// surface particles on its face (surface_tension_force_measured_patch).
template <int Dim>
class MeasuredPatch {
 public:
  explicit MeasuredPatch(double smoothing_length)
      : h_(smoothing_length),
        kernel_(smoothing_length),
        support2_(kernel_.support_radius() * kernel_.support_radius()),
        w0_(kernel_.value(0.0)),
        h_power_(std::pow(smoothing_length, Dim - 1)) {}

  double operator()(const ParticleStore<Dim>& store, const CellList<Dim>& cells,
                    std::size_t i) const {
    static const SpacingFromSurfaceDensity<Dim> calibration;
    const Vec<Dim>& ni = store.normal[i];
    double density = w0_;  // surface particles per unit area around i
    for (const std::uint32_t j : cells.neighbours(i)) {
      if (!store.surface[j] || ni.dot(store.normal[j]) <= 0.0) continue;
      const double r2 = (store.position[i] - store.position[j]).squaredNorm();
      if (r2 < support2_) density += kernel_.value(std::sqrt(r2));
    }
    const double spacing = calibration.spacing(density * h_power_);
    return std::pow(spacing * h_, Dim - 1);
  }

 private:
  double h_;
  CubicSpline<Dim - 1> kernel_;
  double support2_, w0_, h_power_;
};

}  // namespace

template <int Dim>
void surface_tension_force_measured_patch(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                                          double smoothing_length, double surface_tension) {
  const MeasuredPatch<Dim> patch_of(smoothing_length);
  const std::size_t owned = store.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    if (!store.surface[i]) {
      store.body_force[i] = Vec<Dim>::Zero();
      continue;
    }
    const double patch = patch_of(store, cells, i);
    store.body_force[i] =
        (-surface_tension * patch / store.volume[i] * store.curvature[i]) * store.normal[i];
  }
}

template <int Dim>
double measured_surface_area(const ParticleStore<Dim>& store, const CellList<Dim>& cells,
                             double smoothing_length, std::vector<double>& scratch) {
  const MeasuredPatch<Dim> patch_of(smoothing_length);
  return ordered_sum(store.owned, scratch, [&](std::size_t i) {
    return store.surface[i] ? patch_of(store, cells, i) : 0.0;
  });
}

template <int Dim>
double surface_force_power(const ParticleStore<Dim>& store, std::vector<double>& scratch) {
  return ordered_sum(store.owned, scratch, [&](std::size_t i) {
    return store.volume[i] * store.body_force[i].dot(store.velocity[i]);
  });
}

template <int Dim>
double remove_net_surface_force(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                                std::vector<Vec<Dim>>& net_force,
                                std::vector<double>& surface_volume) {
  const std::size_t owned = store.owned;
  net_force.assign(pieces.count(), Vec<Dim>::Zero());
  surface_volume.assign(pieces.count(), 0.0);
  // Serial: the sums must not depend on the thread count (bitwise-reproducible runs).
  for (std::size_t i = 0; i < owned; ++i) {
    if (!store.surface[i]) continue;
    const std::uint32_t p = pieces.piece(i);
    net_force[p] += store.volume[i] * store.body_force[i];
    surface_volume[p] += store.volume[i];
  }
  double largest = 0.0;
  for (std::size_t p = 0; p < net_force.size(); ++p) {
    largest = std::max(largest, net_force[p].norm());
    if (surface_volume[p] > 0.0) net_force[p] /= surface_volume[p];  // now per unit volume
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    if (store.surface[i]) store.body_force[i] -= net_force[pieces.piece(i)];
  }
  return largest;
}

template <int Dim>
double remove_net_surface_torque(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                                 PieceRotation& work) {
  const auto on_surface = [&](std::size_t i) { return store.surface[i] != 0; };
  const auto volume = [&](std::size_t i) { return store.volume[i]; };
  const auto torque = [&](std::size_t i, const Vec<3>& r) {
    return Vec<3>(store.volume[i] * r.cross(lift<Dim>(store.body_force[i])));
  };
  return remove_piece_rotation<Dim>(store.position, store.owned, pieces, on_surface, volume,
                                    torque, store.body_force, work);
}

template void surface_tension_force<2>(ParticleStore<2>&, double, double);
template void surface_tension_force<3>(ParticleStore<3>&, double, double);
template void surface_tension_force_measured_patch<2>(ParticleStore<2>&, const CellList<2>&, double,
                                                      double);
template void surface_tension_force_measured_patch<3>(ParticleStore<3>&, const CellList<3>&, double,
                                                      double);
template double measured_surface_area<2>(const ParticleStore<2>&, const CellList<2>&, double,
                                         std::vector<double>&);
template double measured_surface_area<3>(const ParticleStore<3>&, const CellList<3>&, double,
                                         std::vector<double>&);
template double surface_force_power<2>(const ParticleStore<2>&, std::vector<double>&);
template double surface_force_power<3>(const ParticleStore<3>&, std::vector<double>&);
template double remove_net_surface_force<2>(ParticleStore<2>&, const ConnectedPieces&,
                                            std::vector<Vec<2>>&, std::vector<double>&);
template double remove_net_surface_force<3>(ParticleStore<3>&, const ConnectedPieces&,
                                            std::vector<Vec<3>>&, std::vector<double>&);
template double remove_net_surface_torque<2>(ParticleStore<2>&, const ConnectedPieces&,
                                             PieceRotation&);
template double remove_net_surface_torque<3>(ParticleStore<3>&, const ConnectedPieces&,
                                             PieceRotation&);

}  // namespace meniscus
