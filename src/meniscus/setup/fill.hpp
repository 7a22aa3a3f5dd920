#pragma once
// Initial particles: each body filled with a Cartesian lattice of spacing dx anchored at its
// centre, clipped to the shape: points at centre + (k + phase_a) dx along axis a, k integer.
// The phase is 1/2 (half-spacing offset) when the body's extent along the axis is close to an
// even number of spacings and 0 when close to an odd number, so the outermost points sit half a
// spacing inside the surface on the axes: a rectangle of side 30 dx holds exactly 30 x 30
// particles, a box of side 25 dx exactly 25^3 (a half offset alone would give 24^3), and every
// body is symmetric about its centre either way.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "meniscus/case/case.hpp"
#include "meniscus/core/particles.hpp"
#include "meniscus/setup/shapes.hpp"

namespace meniscus {

// How the initial state of each body came out (logged by the run, written to summary.json).
struct BodyFillReport {
  std::string layout;           // "layers", "packed" or "layers+packed" (body_fitted.hpp), or "lattice"
  int packing_sweeps = 0;
  double packing_last_shift = 0.0;  // m, largest shift of the last packing sweep
  std::size_t particles = 0;
  double target_density = 0.0;  // kg/m^3
  // Equal-mass summation density / rho0 - 1 over the particles whose support lies inside the
  // body (2h from its surface): the packing's own non-uniformity, before the masses fix it.
  double packing_error_min = 0.0, packing_error_max = 0.0;
  // Masses / (rho0 dx^dim), and the density error left after the mass solve (relaxed only).
  double min_mass = std::numeric_limits<double>::infinity();
  double max_mass = -std::numeric_limits<double>::infinity();
  double max_density_error = 0.0;
  int mass_iterations = 0;
};
struct FillReport {
  std::vector<BodyFillReport> bodies;
};

// Particles of all bodies, velocity = body velocity + angular_velocity x (x - centre), body
// index = position in case.bodies. Bodies in order.
//   fill = "lattice": the lattice above, mass rho0 dx^Dim, density rho0 (the paper's start).
//   fill = "relaxed" / "packed": curved shapes in concentric layers / packed by particle shifting
//     (body_fitted.hpp), rectangles and boxes
//     on the lattice; then masses solved so that the plain summation density is uniform: rho0,
//     plus p_L / c^2 with initial_pressure = "laplace" (p_L = sigma (dim - 1) / R of the
//     equal-volume circle / sphere; only with surface tension on), which is the quiet start.
// Expects a validated case of dimension Dim.
template <int Dim>
ParticleStore<Dim> fill_bodies(const Case& c, FillReport* report = nullptr);

// The phase per axis (0 or 1/2, in spacings): 1/2 where round(2 half_extent / dx) is even.
template <int Dim>
Vec<Dim> lattice_phase(const Shape<Dim>& shape, double dx);

// Lattice points of `shape` at spacing dx (what fill_bodies creates for it).
template <int Dim>
std::size_t count_lattice_points(const Shape<Dim>& shape, double dx);

// The lattice points of `shape` as offsets from its centre, x fastest.
template <int Dim>
std::vector<Vec<Dim>> lattice_offsets(const Shape<Dim>& shape, double dx);

// Sum over bodies of volume / dx^Dim: the particle count without filling.
double estimate_particle_count(const Case& c);

// Refuses, with CaseError, a case whose bodies cannot be filled sensibly:
//   key discretization.spacing: more particles (estimated, nothing filled) than the memory
//     available holds or the indices can number (check_particle_budget, particle_budget.hpp);
//   key body[i]: body i yields no particles;
//   key body[j]: a lattice point of body i lies inside body j ("overlaps body[i]").
// The case reader calls it, so a bad case is refused before any output is written.
void validate_geometry(const Case& c);

extern template ParticleStore<2> fill_bodies<2>(const Case&, FillReport*);
extern template ParticleStore<3> fill_bodies<3>(const Case&, FillReport*);
extern template Vec<2> lattice_phase<2>(const Shape<2>&, double);
extern template Vec<3> lattice_phase<3>(const Shape<3>&, double);
extern template std::size_t count_lattice_points<2>(const Shape<2>&, double);
extern template std::size_t count_lattice_points<3>(const Shape<3>&, double);
extern template std::vector<Vec<2>> lattice_offsets<2>(const Shape<2>&, double);
extern template std::vector<Vec<3>> lattice_offsets<3>(const Shape<3>&, double);

}  // namespace meniscus
