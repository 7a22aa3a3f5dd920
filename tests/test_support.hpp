#pragma once
// Small builders shared by the physics tests: cases and lattice drops made in code, so the
// engine tests do not depend on the case reader.
#include <cmath>

#include "meniscus/case/case.hpp"
#include "meniscus/core/particles.hpp"
#include "meniscus/physics/fluid_params.hpp"

namespace meniscus::testing {

inline Case water_case(int dimension, double dx = 2.5e-4) {
  Case c;
  c.source = "<test>";
  c.name = "test";
  c.dimension = dimension;
  // The paper's method, each test switching on the part of Meniscus's method it examines; with
  // the surface force's net removed per piece, so that momentum is conserved to round-off.
  c.method = kPaperMethod;
  apply_method_preset(c);
  c.surface.momentum_correction = "per_piece";
  c.fluid = {1000.0, 1.0e-3, 20.0, 0.0};
  c.discretization.spacing = dx;
  c.discretization.smoothing_ratio = 1.0;
  c.discretization.xsph_epsilon = 0.5;
  c.time.end = 1.0;
  c.surface.model = "none";  // the engine alone; tests of the surface treatment switch it on
  return c;
}

// The right-hand side's constants for tests of the pair loop alone (momentum_and_xsph): rest
// density rho0, h = dx, no viscosity, no XSPH; each test switches on what it examines.
inline SphParams pair_loop_params(double dx, double rho0 = 1000.0) {
  SphParams p;
  p.rest_density = rho0;
  p.viscosity = 0.0;
  p.xsph_epsilon = 0.0;
  p.smoothing_length = dx;
  p.spacing = dx;
  return p;
}

// A disc (2D) or ball (3D) of radius `radius_in_dx` spacings, lattice points at (k + 1/2) dx,
// at rest with density rho0. Marks as surface the particles within `surface_layers` spacings of
// the rim (geometric truth, for tests that need surface flags before detection exists).
template <int Dim>
ParticleStore<Dim> lattice_drop(double dx, double radius_in_dx, double rho0,
                                double surface_layers = 1.0) {
  ParticleStore<Dim> s;
  const int n = static_cast<int>(std::ceil(radius_in_dx)) + 1;
  const double mass = rho0 * std::pow(dx, Dim);
  Eigen::Matrix<int, Dim, 1> k = Eigen::Matrix<int, Dim, 1>::Constant(-n);
  while (true) {
    const Vec<Dim> x = (k.template cast<double>() + Vec<Dim>::Constant(0.5)) * dx;
    const double r = x.norm() / dx;
    if (r < radius_in_dx) {
      s.add(x, Vec<Dim>::Zero(), mass, rho0, 0);
      s.surface.back() = r > radius_in_dx - surface_layers ? 1 : 0;
    }
    int d = 0;
    while (d < Dim && ++k[d] >= n) k[d++] = -n;
    if (d == Dim) break;
  }
  return s;
}

}  // namespace meniscus::testing
