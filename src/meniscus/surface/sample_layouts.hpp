#pragma once
// Particle sets on a disc (2D) or ball (3D) of radius 1 centred at the origin, for measuring
// detection and curvature against the geometric truth (paper Figs 5-8):
//   kShell:   the outer ring / sphere holds about N particles at spacing d (2D: d = 2 pi / N;
//             3D: a quasi-uniform spherical point set, d = sqrt(4 pi / N)); inside, concentric
//             rings / shells at radii 1 - k d, each with its own quasi-uniform points, down to
//             the centre.
//   kLattice: a square / cubic lattice of spacing d clipped to the disc / ball, d chosen so that
//             the outer layer holds about N particles: what a simulation starting from a lattice
//             sees.
// Every particle has mass rho0 d^Dim with rho0 = 1 and h = d.
#include <cstdint>
#include <vector>

#include "meniscus/core/particles.hpp"

namespace meniscus {

enum class Layout { kShell, kLattice };

// Geometric truth per particle.
enum class Truth : std::uint8_t {
  kInterior = 0,  // must not be flagged
  kSurface = 1,   // must be flagged; its curvature and normal are scored
  kEither = 2,    // lattice only: the staircase band d/2 <= 1 - |x| <= d, not scored
};

template <int Dim>
struct SampleSet {
  ParticleStore<Dim> store;
  std::vector<Truth> truth;  // per particle
  double spacing = 0.0;      // d (= h)
  double radius = 1.0;
};

// Defined per dimension (sample_layouts_2d.cpp, sample_layouts_3d.cpp).
template <int Dim>
SampleSet<Dim> sample_ball(Layout layout, std::size_t surface_particles);

// Truth for the lattice layout: kSurface where 1 - |x| < d/2, kInterior where 1 - |x| > d,
// kEither between. The shell layout marks its outer ring / shell kSurface, the rest kInterior.

}  // namespace meniscus
