#pragma once
// Arc coverage test for 2D free-surface particles (Dilts 2000; Zhang 2010 section 2.1.1, Eq 8).
//
// Particle i carries a circle of radius r. A neighbour j at distance 0 < d < 2r, in direction
// theta, covers the arc (theta - a, theta + a) of that circle with a = acos(d / 2r): the part of
// i's circle inside j's circle. i is inside the fluid when the arcs cover [0, 2 pi) (Eq 8).
// The sweep is exact up to kArcGapTolerance and does not depend on the order of the neighbours.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/vector.hpp"

namespace meniscus {

inline constexpr double kTwoPi = 6.283185307179586476925286766559;

// Gaps narrower than this (radians) count as covered. Two arcs that meet exactly (a neighbour
// configuration exactly at tangency, e.g. a square lattice with r = dx / sqrt(2)) leave a gap of
// a few ulps of 2 pi from acos / atan2 round-off; 1e-10 rad is far above that round-off and far
// below any gap a particle configuration away from exact tangency produces.
inline constexpr double kArcGapTolerance = 1.0e-10;

// Neighbours closer than this fraction of r coincide with i: they cover nothing definite.
inline constexpr double kCoincidentFraction = 1.0e-12;

// A covered arc: begin in [0, 2 pi), end = begin + width (may exceed 2 pi: the arc wraps).
struct Arc {
  double begin = 0.0;
  double end = 0.0;
};

struct ArcCoverage {
  bool covered = false;        // Eq 8 holds: the particle is inside
  bool has_direction = false;  // false only when there was no arc at all
  double gap_width = 0.0;      // widest uncovered arc (2 pi with no arc, 0 when covered)
  double gap_middle = 0.0;     // its mid-angle in [0, 2 pi): an outward direction
  double gap_total = 0.0;      // all uncovered arcs together: how exposed the particle is
};

// The arc of i's circle covered by the circle of a neighbour at `offset` = x_j - x_i.
// False for a coincident (d ~ 0) or tangent / distant (d >= 2r) neighbour: nothing is added.
bool covered_arc(const Vec<2>& offset, double radius, Arc& arc);

// Sorts `arcs` in place by begin and sweeps them once around the circle.
ArcCoverage sweep_arcs(std::span<Arc> arcs, double tolerance = kArcGapTolerance);

// Coverage of particle i by its neighbours (any list; only those within 2r count). `buffer` is
// cleared and refilled: its capacity is kept between calls, so a reused buffer never allocates
// once it has held the largest neighbourhood.
ArcCoverage particle_coverage(std::span<const Vec<2>> positions, std::size_t i,
                              std::span<const std::uint32_t> neighbours, double radius,
                              std::vector<Arc>& buffer);

// Cheap proof that a particle is covered, tried before the sweep: kSamples directions
// 2 pi / kSamples apart, each standing for the arc of half-width delta = pi / kSamples about it
// (plus a margin), so that their arcs tile the circle. When each sample's arc lies inside one
// neighbour's covered arc (angle to the neighbour below a - delta, with a slack of 1e-12 in its
// cosine), the neighbours cover the circle and the sweep would find no gap either. It only
// ever answers "covered": a particle it does not prove covered goes to the sweep, so the flags,
// directions and exposures are those of the sweep alone (tests/surface_2d_test.cpp). It needs
// two square roots per neighbour where the sweep needs an atan2, an acos and a sort, and its
// loop over the samples has no branch.
class ArcCertificate {
 public:
  static constexpr int kSamples = 32;
  ArcCertificate();
  bool covered(std::span<const Vec<2>> positions, std::size_t i,
               std::span<const std::uint32_t> neighbours, double radius) const;

 private:
  std::array<double, kSamples> cos_{}, sin_{};  // the sample directions
  double cos_delta_ = 1.0, sin_delta_ = 0.0;
};

// The unit vector at angle theta.
inline Vec<2> direction_of(double theta) { return Vec<2>(std::cos(theta), std::sin(theta)); }

}  // namespace meniscus
