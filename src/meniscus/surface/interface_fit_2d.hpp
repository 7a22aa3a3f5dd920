#pragma once
// Interface curve through a 2D free-surface particle (Zhang 2010 sections 2.1.2-2.1.3).
//
// Local frame (Eqs 9-15): origin O' at the mean of the neighbours within the kernel support 2h,
// y' axis from O' toward the particle (outward), x' axis the y' axis turned by -90 degrees. The
// rotation is built from that unit axis directly (e_x' = (cos a, sin a), e_y' = (-sin a, cos a)
// of Eqs 14-15 without the angle a of Eq 11). Coordinates are taken relative to the particle, so
// it sits at x' = 0 and every derivative is evaluated there.
//
// Fit (Eqs 16-17): Lagrange interpolation through the particle and its surface neighbours within
// 2h chosen by abscissa; kPaper: the nearest on each side (3 points, quadratic, as the paper);
// kHighOrder: the two nearest on each side (5 points, quartic); kLeastSquares: a weighted
// least-squares quadratic over all of them (the Lagrange fits where it is ill-posed). Curvature Eq 18 and normal
// Eqs 19-20 read as NOTES.md says: kappa = -P'' / (1 + P'^2)^(3/2), signed, positive where the
// surface is convex seen from outside (P'' < 0 with y' outward); n = (-P', 1) / |.| rotated back,
// the OUTWARD normal. The paper's force sigma kappa n_paper / dx becomes -sigma kappa n / dx.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/surface/free_surface.hpp"

namespace meniscus {

// Stencil abscissae closer than this (times h, = dx here) to the particle's or to each other are
// degenerate (a divided difference over them amplifies position noise without bound).
inline constexpr double kMinAbscissaGap = 0.05;
// The particle lies within this distance (times h) of O': the frame axis is undefined and the
// detection direction is used instead.
inline constexpr double kDegenerateOffset = 1.0e-6;

// Reach (times h) of the kLeastSquares stencil, as the 3D MLS: two ring neighbours on each side
// of a particle on a surface spaced h, where 2h holds only one.
inline constexpr double kLeastSquaresReach = 3.0;

// A surface neighbour in the local frame.
struct StencilPoint {
  double x = 0.0;
  double y = 0.0;
  double weight = 0.0;      // least-squares weight
  double distance2 = 0.0;   // squared distance to the particle
  std::uint32_t index = 0;  // tie-break, so the choice does not depend on the list order
};

struct InterfaceFit {
  FitStatus status = FitStatus::kFailed;
  double curvature = 0.0;          // signed, 1/m
  Vec<2> normal = Vec<2>::Zero();  // outward unit normal (the detection direction if kFailed)
};

// Fits the interface at surface particle i. `neighbours` may reach beyond 2h: O' takes those
// within 2h, the stencil the surface neighbours within 2h (kLeastSquares: kLeastSquaresReach h).
// `detection_direction` (unit or zero) is the frame axis where O' coincides with the particle
// and the normal where no fit exists. `buffer` is reused (capacity kept). `face`, when not
// empty, holds every particle's detection direction: surface neighbours whose direction points
// against the frame axis (the far side of a sheet one or two particles thick) are left out of
// the stencil.
InterfaceFit fit_interface_2d(const ParticleStore<2>& store, std::size_t i,
                              std::span<const std::uint32_t> neighbours, double h,
                              Reconstruction method, const Vec<2>& detection_direction,
                              std::vector<StencilPoint>& buffer,
                              std::span<const Vec<2>> face = {});

// Finite-difference weights at x = 0 for the values at abscissae z[0..n) (Fornberg 1988):
// c[k][m] multiplies f(z[k]) in the m-th derivative, m = 0, 1, 2. Equal to differentiating the
// Lagrange polynomial of Eqs 16-17 through those points. n <= kMaxStencil.
inline constexpr int kMaxStencil = 5;
void lagrange_weights_at_zero(const double* z, int n, double (*c)[3]);

}  // namespace meniscus
