#pragma once
// Sphere coverage test of Haque & Dilts (2007), the 3D free-surface detection of Zhang (2010,
// section 2.2.1), as NOTES.md reconstructs it.
//
// Particle i carries a sphere of radius r. A neighbour j at distance 0 < d < 2r covers the open
// cap {v : v . u_j > cos a_j} of i's unit sphere of directions, u_j the direction to j and
// cos a_j = d / (2r): exactly the points of i's sphere closer than r to j. The uncovered set U is
// closed; when it is neither empty nor the whole sphere its boundary lies on cap rims. So the
// sphere is covered iff every rim point lies inside some other (open) cap. On rim j,
// v(phi) = cos a_j u_j + sin a_j (cos phi e1 + sin phi e2), and cap k covers
// {phi : rho cos(phi - psi) > cos a_k - cos a_j (u_j . u_k)}: all, none or one arc in closed
// form. The arcs are sorted and swept per rim with wrap-around; any gap means surface.
// Cost O(Na^2 log Na) per particle, no allocation once the scratch has grown.
//
// Outward direction: the area-weighted mean direction of U, its vector area
// int_U v dA = 1/2 oint_{dU} v x dv, summed in closed form over the uncovered rim arcs (each
// traversed with U on its left). It points away from the neighbours (a pair: -u_j; a flat
// face: the face normal) and is zero when U is empty, the whole sphere (no neighbour) or
// symmetric (a particle in the middle of a filament).
//
// Tolerances, all fixed, so the result is a deterministic function of the positions:
//   - neighbours with d < kCoincident r are skipped (a coincident sphere covers no point of i's);
//     caps with sin a < kGapTolerance (tangent spheres) are skipped: their rims would only carry
//     gaps below the tolerance;
//   - a cap is dropped when it lies inside a kept larger one up to 1e-12 in cos of the angle
//     (about 1.4e-6 rad), which also removes exact duplicates; dropping never opens a gap wider
//     than the tolerance below;
//   - a gap counts when its arc length on the unit sphere, sin a_j * dphi, exceeds
//     kGapTolerance = 1e-6 rad: lattices put several rims through one point, and these
//     zero-width gaps (and acos's sqrt(eps) error at tangency) must not flag interior particles.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/vector.hpp"

namespace meniscus {

struct SphereCap {
  Vec<3> axis;    // u_j
  Vec<3> e1, e2;  // orthonormal, e1 x e2 = axis: the rim parametrisation
  double cos_a = 0.0, sin_a = 0.0;
};

struct CapRank {  // a cap's sort key beside it, so the sort reads no cap
  double cos_a = 0.0;
  std::uint32_t index = 0;
};

struct RimArc {
  double begin = 0.0, end = 0.0;  // phi, begin in [0, 2 pi), end <= 2 pi
};

// Per-thread buffers, grown by reserve() before a parallel loop and never inside it.
struct SphereCoverageScratch {
  std::vector<SphereCap> caps;
  std::vector<SphereCap> near;    // the certificate's first try: the nearest neighbours' caps
  std::vector<double> best;       // per certificate direction: its margin inside the best cap
  std::vector<double> threshold;  // per cap: cos(a - delta), or 2 when it holds no sample
  std::vector<SphereCap> kept;
  std::vector<double> kx, ky, kz, kcos, ksin;  // the kept caps' axes, cos a and sin a
  std::vector<double> bc, bs, rhs;             // one rim against every kept cap
  std::vector<double> rim_hold;                // its threshold per cap for the rim samples
  std::vector<CapRank> order;
  std::vector<RimArc> arcs;

  void reserve(std::size_t neighbours);
};

struct CoverageResult {
  bool uncovered = true;            // on the free surface
  Vec<3> outward = Vec<3>::Zero();  // unit mean direction of the uncovered set, or zero
  std::uint32_t caps = 0;           // caps left after dropping contained ones (diagnostics)
  bool certified = false;           // proved covered by the certificate, exact test skipped
  std::uint32_t rims_held = 0;      // of the `caps` rims, those the certificate proved covered
  // Length of the uncovered set's boundary on the unit sphere: how exposed the particle is. It
  // grows from 0 as a gap opens, so it measures a particle that has only just become uncovered.
  // 0 also when no neighbour is within 2 r (no boundary at all).
  double rim_length = 0.0;
};

// Cheap proof of coverage, tried before the exact test: sample directions whose balls of
// angular radius `delta` cover the sphere (an icosahedral geodesic grid; delta bounds the
// largest circumradius of its triangles, plus a margin). If every sample's delta-ball lies inside
// one cap, the caps cover the sphere, with margin, so the exact test would say covered too: the
// filter only ever answers "interior", never changes a result (checked in
// tests/surface_3d_test.cpp), and spares the O(Na^2) test for most interior particles.
// It is tried first with the caps of the neighbours closer than near_fraction * 2 r alone: they
// are the widest and usually cover the sphere by themselves, and a proof from some of the caps
// is a proof for all of them. Only when that fails are all the caps built and tried.
struct CoverageCertificate {
  // The exact test of a surface particle goes rim by rim. A rim is proved covered (it bounds no
  // uncovered point, so it adds nothing) when each of kRimSamples equal arcs of it lies inside one
  // other cap; its arcs, an acos and an atan2 per cutting cap and a sort, are then skipped.
  // 16: detection of the 3D drop and off-centre collision (40 steps) 0.94-0.95 of its time
  // with 32 and 0.96-1.02 of it with 8 or 24; 64 is 1.17.
  static constexpr int kRimSamples = 16;
  std::array<double, kRimSamples> rim_cos{}, rim_sin{};  // of the samples' angles 2 pi q / S
  std::vector<Vec<3>> directions;
  std::vector<double> x, y, z;              // the same by component, for the vectorised test
  double delta = 0.0;                       // radians
  double cos_delta = 1.0, sin_delta = 0.0;  // of delta, once rather than per particle
  double near_fraction = 0.6;               // 0: no first try
  // Geodesic grid of the icosahedron with each edge cut into `frequency` parts.
  static CoverageCertificate geodesic(int frequency);
};

inline constexpr double kCoverageGapTolerance = 1e-6;
// The most certificate directions the scratch holds: frequency 6 (362) and below.
inline constexpr std::size_t kMaxCertificateDirections = 362;
inline constexpr double kCoverageCoincident = 1e-12;

// Coverage of the sphere of radius `radius` about `centre` by the spheres (same radius) of the
// listed neighbours; neighbours at 2 r or beyond are ignored. `scratch` must have been reserved
// for at least neighbours.size() entries. `certificate` (optional) is tried first, unless
// `expect_uncovered` (the particle was on the surface at the last detection, so the proof would
// most likely fail after doing most of its work); its rim samples serve the exact test either
// way. Neither changes the result, only its cost and the `certified` and `caps` diagnostics.
CoverageResult sphere_coverage(const Vec<3>& centre, std::span<const std::uint32_t> neighbours,
                               std::span<const Vec<3>> positions, double radius,
                               SphereCoverageScratch& scratch,
                               const CoverageCertificate* certificate = nullptr,
                               bool expect_uncovered = false);

}  // namespace meniscus
