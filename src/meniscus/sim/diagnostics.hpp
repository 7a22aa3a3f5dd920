#pragma once
// Whole-body diagnostics of a particle set, written to diagnostics.csv.
//   moment_xx = sum_i m_i (x_i - x_c)^2 / M   (mass-weighted second moment about the centroid, m^2)
//   volume    = sum_i m_i / rho_i
//   extent_x  = max_i x_i - min_i x_i
//   angular momentum about the origin, sum_i m_i x_i x v_i (z component in 2D)
//   surface_work, surface_energy: set by the simulation (below)
// Sums are taken in fixed blocks of particles and the blocks added in order, so the values do
// not depend on the thread count (needed for reproducible and bitwise-restartable runs).
#include <limits>
#include <string>
#include <vector>

#include "meniscus/core/particles.hpp"

namespace meniscus {

template <int Dim>
struct Diagnostics {
  long step = 0;
  double time = 0.0;
  double dt = 0.0;
  double kinetic_energy = 0.0;
  double compression_energy = 0.0;  // sum m e(rho), see equation_of_state.hpp
  double mass = 0.0;
  double volume = 0.0;
  std::size_t surface_particles = 0;
  Vec<Dim> centroid = Vec<Dim>::Zero();
  Vec<Dim> moment = Vec<Dim>::Zero();  // diagonal second moments about the centroid
  Vec<Dim> extent = Vec<Dim>::Zero();
  Vec<Dim> momentum = Vec<Dim>::Zero();
  AngularVec<Dim> angular_momentum = AngularVec<Dim>::Zero();
  double max_speed = 0.0;
  double min_density = 0.0;
  double max_density = 0.0;
  // The energy budget of the surface force (0 without surface tension): its work since t = 0,
  // sum over steps of dt sum_i V_i f_i . v_i at the mid-step state that advances the velocities,
  // and sigma times the interface area measured from the surface particles' spacing
  // (measured_surface_area). An energy-consistent force has surface_work equal to the fall of
  // surface_energy from its initial value.
  double surface_work = 0.0;
  double surface_energy = 0.0;
};

namespace detail {
// Sums over one block of particles.
template <int Dim>
struct DiagnosticsPartial {
  double kinetic = 0.0, compression = 0.0, mass = 0.0, volume = 0.0;
  std::size_t surface = 0;
  Vec<Dim> first = Vec<Dim>::Zero();  // sum m x
  Vec<Dim> momentum = Vec<Dim>::Zero();
  AngularVec<Dim> angular = AngularVec<Dim>::Zero();
  Vec<Dim> lo = Vec<Dim>::Constant(std::numeric_limits<double>::infinity());
  Vec<Dim> hi = Vec<Dim>::Constant(-std::numeric_limits<double>::infinity());
  double max_speed2 = 0.0;
  double min_rho = std::numeric_limits<double>::infinity();
  double max_rho = -std::numeric_limits<double>::infinity();
  Vec<Dim> second = Vec<Dim>::Zero();  // sum m (x - xc)^2, second pass
};

}  // namespace detail

template <int Dim>
class DiagnosticsCalculator {
 public:
  Diagnostics<Dim> compute(const ParticleStore<Dim>& store, double rest_density,
                           double sound_speed);

 private:
  std::vector<detail::DiagnosticsPartial<Dim>> scratch_;  // per-block sums, reused between calls
};

// The CSV header and one row (no trailing newline in the header; rows end with '\n').
template <int Dim>
std::string diagnostics_csv_header();
template <int Dim>
std::string diagnostics_csv_row(const Diagnostics<Dim>& d);

}  // namespace meniscus
