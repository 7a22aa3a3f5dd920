#pragma once
// How round a drop is, from the surface particles of a particle frame. The largest / smallest
// extent along the axes is 1 for an axis-aligned cube as for a sphere (and the inertia tensor is
// isotropic for both), so neither sees the corners the cube must lose. Here the surface
// particles' distance from the centroid of all particles, r(u) over the unit direction u, is
// fitted by least squares with a smooth outline: the homogeneous polynomials of degree L and
// L - 1 in the components of u, which on the circle / sphere span exactly the harmonics of
// degree up to L (2L + 1 Fourier modes in 2D, (L + 1)^2 spherical harmonics in 3D). The fit
// averages out the particles' scatter about the surface, and its largest over smallest radius
// over all directions is the outline's aspect ratio: 1 for a circle or sphere, 1.1 for the
// drops' ellipse, and for a cube what its degree-L outline gives (test outline_roundness_test).
#include <cstddef>
#include <limits>

#include "meniscus/validation/flying_particles.hpp"

namespace meniscus {

struct OutlineRoundness {
  std::size_t surface_particles = 0;
  int degree = 0;
  double mean_radius = std::numeric_limits<double>::quiet_NaN();  // over the directions, m
  double min_radius = std::numeric_limits<double>::quiet_NaN();   // of the fitted outline, m
  double max_radius = std::numeric_limits<double>::quiet_NaN();
  double aspect_ratio = std::numeric_limits<double>::quiet_NaN();  // max / min
  // Root mean square of the surface particles' radii about the fit, m: their scatter.
  double residual_rms = std::numeric_limits<double>::quiet_NaN();
};

constexpr int kOutlineDegree = 6;  // up to the cube's n = 4 and n = 6 modes

// std::invalid_argument when the frame has no surface column, a degree below 2, or fewer
// surface particles than three per fitted function.
OutlineRoundness outline_roundness(const FramePositions& frame, int degree = kOutlineDegree);

}  // namespace meniscus
