#pragma once
// Interface reconstruction on a 3D free-surface particle (Zhang 2010, sections 2.2.2-2.2.3).
//
//   1. Local frame (Eqs 21-29): origin O' = mean of the neighbours within 2h, z' from O' toward
//      the particle. Eq 25 crosses with the world y axis unless z' is parallel to it; we cross
//      with the world axis least parallel to z': the same frame family without the loss of
//      precision as z' nears y. A particle at O' (|x_i - O'| < 1e-6 h) takes z' from the
//      coverage test's outward direction (reported as FitStatus::kFallback).
//   2. Moving least squares height function z' = f(x', y') (Eqs 30-43) through the particle and
//      its surface neighbours closer than R_w, evaluated at the particle (x' = y' = 0), origin
//      at the particle (a shift of z' changes no derivative). Weights: the cubic spline of the
//      in-plane distance with support R_w (Eq 33, "the same as in SPH"; R_w is ours, see
//      fit_params). Derivatives: the full MLS ones, Eqs 44-47 derived afresh from Eqs 42-43
//      (Eq 45 is misprinted): with A a = b,
//        a_,k  = A^-1 (b_,k - A_,k a)
//        a_,kl = A^-1 (b_,kl - A_,k a_,l - A_,l a_,k - A_,kl a)
//        f_,k  = p_,k . a + p . a_,k,   f_,kl = p_,kl . a + p_,k . a_,l + p_,l . a_,k + p . a_,kl
//      Every result uses these; the diffuse ones (f_,k = p_,k . a, ...) exist for comparison.
//   3. Normal (Eq 50) rotated back to world, outward because z' points away from O'; curvature
//      from Eq 59 as the signed total curvature kappa = -2H (H of the outward height function),
//      positive on a drop: 2 on the unit sphere.
//
// The moment matrix is Jacobi-scaled (unit diagonal, so its conditioning measures the point
// geometry and not the units of the monomials), Cholesky-factorised, and used only when its
// exact reciprocal 1-norm condition number, from the inverse, is at least FitParams::min_rcond
// (1e-6; measured: >= 6e-3 on the ball layouts, >= 2e-5 at the edges of jittered blocks for the
// quartic, >= 4e-2 for the quadratic). Otherwise the fit falls back (FitStatus::kFallback): to
// lower complete bases down to quadratic, each also at the wider stencil if the neighbour lists
// reach further, then to the isotropic paraboloid [1, x, y, x^2 + y^2]. If all of these are
// ill-posed the fit fails (FitStatus::kFailed): curvature 0, normal = the coverage direction.
// Nothing ill-conditioned is inverted.
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/vector.hpp"
#include "meniscus/surface/free_surface.hpp"

namespace meniscus {

enum class MlsBasis : std::uint8_t {
  kParaboloid,  // 1, x, y, x^2 + y^2 (4 terms; fallback only)
  kQuadratic,   // Eq 30 (6 terms)
  kCubic,       // 10 terms
  kQuartic,     // 15 terms
};

enum class MlsDerivatives : std::uint8_t {
  kFull,     // derivatives of the MLS approximant, dA and dB included (used for all results)
  kDiffuse,  // derivatives of the local polynomial only
};

// First and second derivatives of the height function at the particle, in the local frame.
struct HeightDerivatives {
  double f = 0.0;  // the approximant itself, z^h(0) (Eq 42)
  double fx = 0.0, fy = 0.0, fxx = 0.0, fxy = 0.0, fyy = 0.0;
};

struct MlsFit {
  bool ok = false;     // false: moment matrix singular or worse conditioned than allowed
  double rcond = 0.0;  // reciprocal 1-norm condition number of the Jacobi-scaled moment matrix
  HeightDerivatives d;
};

// MLS fit of z = f(x, y) through `points` (local coordinates, any length unit L; the weight
// support is 1 in these units: the caller divides by R_w), evaluated at x = y = 0.
// Derivatives come out in units of L. A point with in-plane distance >= 1 has zero weight.
MlsFit mls_height_fit(std::span<const Vec<3>> points, MlsBasis basis, MlsDerivatives kind,
                      double min_rcond);

// Outward unit normal (Eq 50, local frame) and signed total curvature (-2 H, Eq 59) from the
// height derivatives; curvature in 1/L.
Vec<3> height_normal(const HeightDerivatives& d);
double height_total_curvature(const HeightDerivatives& d);

// Rows: x', y', z' in world coordinates.
struct LocalFrame {
  Mat<3> axes = Mat<3>::Identity();
  bool valid = false;           // false: no direction available
  bool from_detection = false;  // the particle sat at O'; z' is the coverage direction
};

// Frame with z' along `z_axis` (any length); invalid for a zero or non-finite axis.
LocalFrame frame_about(const Vec<3>& z_axis);
// z' from `origin` (O') toward `particle` (Eqs 24-26), or along `fallback` when they coincide
// within 1e-6 h.
LocalFrame local_frame(const Vec<3>& particle, const Vec<3>& origin, const Vec<3>& fallback,
                       double h);

// The unit normal of the least-squares plane through `points` (the eigenvector of the smallest
// eigenvalue of their covariance), signed to have a non-negative dot product with `side`; zero
// when the points do not span a plane (fewer than three, or all on a line).
Vec<3> surface_plane_normal(std::span<const Vec<3>> points, const Vec<3>& side);

struct FitParams {
  double h = 0.0;             // smoothing length
  double support = 0.0;       // R_w: weight support and 3D reach of the fit neighbours, m
  double wide_support = 0.0;  // R_w of the wider-stencil fallback (<= the neighbour radius)
  MlsBasis basis = MlsBasis::kQuadratic;
  MlsDerivatives derivatives = MlsDerivatives::kFull;
  double min_rcond = 1e-6;
  bool refine_frame = false;  // refit once with z' along the first fit's normal
  // z' normal to the least-squares plane of the same-face surface neighbours within 2h (on the
  // particle's side of it; surface_plane_normal()) instead of from O' (Eq 24), where the cosine
  // between the two is below this: 1 always, -2 never (the paper's).
  double plane_frame_below_cosine = -2.0;
};

// The two reconstructions, as measured on the ball layouts (tests/surface_3d_test.cpp):
//   kPaper: the paper's method, quadratic basis, frame from O', full derivatives, R_w = 3h.
//     R_w = 2h (the SPH support) is well conditioned too, but its worst errors are 1.3-2x larger
//     on the shell layout and 1.5-1.8x on a lattice. First order, as the paper's Fig 8: z' is
//     tilted from the normal by an angle that does not shrink with h, which lets the cubic part
//     of the surface into f_xx.
//   kHighOrder: quartic basis (15 terms), R_w = 4h, and the fit repeated once in the frame of
//     the first normal (removing the tilt). Fourth order on the shell layout; R_w < 3.5h makes
//     the quartic wild on lattice staircases.
FitParams fit_params(Reconstruction reconstruction, double h);

// Neighbour radius the reconstruction needs from the CellList: max(2h for O', R_w for the fit),
// i.e. 3h for kPaper and 4h for kHighOrder.
double reconstruction_radius(Reconstruction reconstruction, double h);

struct InterfaceFit {
  Vec<3> normal = Vec<3>::Zero();
  double curvature = 0.0;
  FitStatus status = FitStatus::kFailed;
  MlsBasis basis = MlsBasis::kQuadratic;  // basis of the accepted fit
  std::uint32_t points = 0;               // fit points, the particle included
  double rcond = 0.0;                     // of the accepted fit's scaled moment matrix
};

struct InterfaceFitScratch {
  std::vector<Vec<3>> local;     // fit points in the local frame (unscaled)
  std::vector<Vec<3>> scaled;    // the same divided by R_w
  std::vector<double> distance;  // 3D distance to the particle
  void reserve(std::size_t neighbours);
};

// Reconstruction on surface particle i: frame, fit (with fallbacks), normal and curvature.
// `surface` flags and `detection_normal` (coverage directions) are read for all particles; a
// surface neighbour is used only if its coverage direction is zero or within 120 degrees of z'
// (the far side of a thin sheet, which faces the other way, is not part of this interface).
InterfaceFit fit_interface_3d(std::size_t i, std::span<const Vec<3>> positions,
                              std::span<const std::uint8_t> surface,
                              std::span<const Vec<3>> detection_normal,
                              std::span<const std::uint32_t> neighbours, const FitParams& params,
                              InterfaceFitScratch& scratch);

}  // namespace meniscus
