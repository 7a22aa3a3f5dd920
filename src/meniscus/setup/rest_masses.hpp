#pragma once
// Particle masses that make a set of positions a rest state: the plain summation density
// (Eq 1) equals rho0 at every particle, so the initial pressure is zero everywhere, the free
// surface included. A lattice clipped to a shape with equal masses is not at rest: its outer
// layers are under-dense (about 0.8 rho0 on the rim), so they start with a tension of order
// 0.2 rho0 c^2 that flings the surface inward.
//
// Solved by the multiplicative fixed point m_i <- m_i rho0 / rho_i, which keeps masses positive
// and converges in a few tens of sweeps on lattices.
#include <cstdint>
#include <vector>

#include "meniscus/core/particles.hpp"

namespace meniscus {

struct RestMassesResult {
  int iterations = 0;
  double max_density_error = 0.0;  // max |rho_i / rho0 - 1| after the last sweep
};

template <int Dim>
RestMassesResult set_rest_masses(ParticleStore<Dim>& store, double smoothing_length,
                                 double rest_density, double tolerance = 1e-10,
                                 int max_iterations = 500);

// The general form: particle i's summation density is driven to target[i] by scaling the
// masses of the particles with adjustable[i] != 0 (the others keep theirs). store.density is
// left at the final summation density.
template <int Dim>
RestMassesResult set_target_masses(ParticleStore<Dim>& store, double smoothing_length,
                                   const std::vector<double>& target,
                                   const std::vector<std::uint8_t>& adjustable,
                                   double tolerance = 1e-10, int max_iterations = 500);

}  // namespace meniscus
