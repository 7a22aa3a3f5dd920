#pragma once
// The relaxation pass of fill = "relaxed" (the quiet start). The layered packing with solved
// masses has a uniform density, but it is not the discrete equilibrium of the scheme with
// surface tension: the surface force acts on one layer of particles and the pressure that holds
// it comes through truncated kernel sums, so the outer layers must settle into a slightly
// non-uniform state first. Started from the packing, a drop rings with acoustic waves of
// ~0.05 m/s (a pressure noise of ~1 kPa, above the Laplace pressure of the paper's drops) that
// viscosity does not damp.
//
// So each curved relaxed body is first brought to rest in its equilibrium shape, the circle /
// sphere of the same volume, by damped SPH: the full right-hand side (surface force included),
// velocities multiplied by (1 - damping) after every step, until the largest speed falls below
// the tolerance. It is then stretched back onto its shape by the same volume-preserving map as
// the packing (body_fitted.hpp), keeping its masses and, for the continuity density, its
// relaxed densities. Rectangles and boxes are not relaxed (with surface tension they are not an
// equilibrium shape to relax in).
// fill = "packed" bodies relax the same way. Its measures are the drop's own: it stops once
// the largest speed is below `relax.tolerance` of the capillary speed sqrt(sigma / (rho R)) of
// the largest relaxed body (the start's motion is then as small as the spurious currents a
// static drop may keep), but not before the damped velocities have answered the forces (a fill
// at rest looks at rest until then), and after `relax.capillary_times` capillary times
// sqrt(rho R^3 / sigma) at most.
#include <cstddef>

#include "meniscus/case/case.hpp"
#include "meniscus/core/particles.hpp"

namespace meniscus {

struct RelaxReport {
  bool ran = false;
  long steps = 0;
  double simulated_time = 0.0;  // s
  double initial_max_speed = 0.0;  // m/s, the packing's largest speed after its first step
  double final_max_speed = 0.0;    // m/s
  double tolerance = 0.0;          // m/s, relaxation_speed_tolerance
  // Whether it stopped below the tolerance; false when relax.capillary_times ended it first and
  // the drop starts the run still moving.
  bool at_rest = false;
  double min_density = 0.0, max_density = 0.0;  // kg/m^3 after relaxation
};

// Whether relax_bodies relaxes body b of `c`: surface tension on, relax.capillary_times > 0,
// and a circle, ellipse, sphere or ellipsoid not filled as a lattice.
bool relaxes_body(const Case& c, std::size_t b);

// s: the relaxation's length, relax.capillary_times capillary times sqrt(rho R^3 / sigma) of
// the largest relaxed body (at most: it stops at the tolerance); 0 where no body relaxes.
double relaxation_time(const Case& c);

// Its steps at the case's initial time step, for cost estimates.
long relaxation_steps(const Case& c);

// m/s: the relaxation stops once the largest speed is below this, relax.tolerance times the
// capillary speed sqrt(sigma / (rho R)) of the largest relaxed body; 0 where none relaxes.
double relaxation_speed_tolerance(const Case& c);

// Relaxes the particles of every body with fill = "relaxed" or "packed" and an ellipsoidal
// shape, in place.
// `store` is what fill_bodies made of `c`. No-op without surface tension.
template <int Dim>
RelaxReport relax_bodies(const Case& c, ParticleStore<Dim>& store);

}  // namespace meniscus
