#include "meniscus/surface/arc_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meniscus {

bool covered_arc(const Vec<2>& offset, double radius, Arc& arc) {
  const double d = offset.norm();
  if (d <= kCoincidentFraction * radius || d >= 2.0 * radius) return false;
  double theta = std::atan2(offset.y(), offset.x());
  if (theta < 0.0) theta += kTwoPi;
  if (theta >= kTwoPi) theta -= kTwoPi;  // -0 or -tiny rounded up to 2 pi
  const double a = std::acos(d / (2.0 * radius));
  double begin = theta - a;
  if (begin < 0.0) begin += kTwoPi;
  arc.begin = begin;
  arc.end = begin + 2.0 * a;
  return true;
}

ArcCoverage sweep_arcs(std::span<Arc> arcs, double tolerance) {
  ArcCoverage result;
  if (arcs.empty()) {
    result.gap_width = kTwoPi;
    result.gap_total = kTwoPi;
    return result;
  }
  std::sort(arcs.begin(), arcs.end(), [](const Arc& a, const Arc& b) {
    return a.begin < b.begin || (a.begin == b.begin && a.end < b.end);
  });
  // Wrap handling without splitting arcs: what lies past 2 pi covers [0, max_end - 2 pi); if no
  // arc wraps, max_end - 2 pi < 0 and the first gap found below is exactly the one that straddles
  // the angle 0. Either way, after the sweep the coverage reaches max_end = start + 2 pi.
  double reach = arcs[0].end;
  for (const Arc& a : arcs) reach = std::max(reach, a.end);
  reach -= kTwoPi;
  for (const Arc& a : arcs) {
    const double gap = a.begin - reach;
    if (gap > tolerance) result.gap_total += gap;
    if (gap > tolerance && gap > result.gap_width) {
      result.gap_width = gap;
      result.gap_middle = 0.5 * (a.begin + reach);
    }
    reach = std::max(reach, a.end);
  }
  result.covered = result.gap_width == 0.0;
  result.has_direction = true;
  if (result.gap_middle < 0.0) result.gap_middle += kTwoPi;
  return result;
}

ArcCoverage particle_coverage(std::span<const Vec<2>> positions, std::size_t i,
                              std::span<const std::uint32_t> neighbours, double radius,
                              std::vector<Arc>& buffer) {
  buffer.clear();
  Arc arc;
  for (const std::uint32_t j : neighbours) {
    if (covered_arc(positions[j] - positions[i], radius, arc)) buffer.push_back(arc);
  }
  return sweep_arcs(buffer);
}

ArcCertificate::ArcCertificate() {
  for (int k = 0; k < kSamples; ++k) {
    const double theta = kTwoPi * k / kSamples;
    cos_[static_cast<std::size_t>(k)] = std::cos(theta);
    sin_[static_cast<std::size_t>(k)] = std::sin(theta);
  }
  // Half the spacing of the samples, and a margin far above the rounding of their angles.
  const double delta = 0.5 * kTwoPi / kSamples + 1e-9;
  cos_delta_ = std::cos(delta);
  sin_delta_ = std::sin(delta);
}

bool ArcCertificate::covered(std::span<const Vec<2>> positions, std::size_t i,
                             std::span<const std::uint32_t> neighbours, double radius) const {
  // Per sample, the largest v . (x_j - x_i) - threshold_j over the neighbours: positive where
  // some neighbour holds the sample's arc.
  std::array<double, kSamples> best;
  best.fill(-std::numeric_limits<double>::infinity());
  const double two_r = 2.0 * radius;
  const Vec<2> centre = positions[i];
  for (const std::uint32_t j : neighbours) {
    const Vec<2> offset = positions[j] - centre;
    const double d2 = offset.squaredNorm();
    if (d2 >= two_r * two_r) continue;
    const double d = std::sqrt(d2);
    const double cos_a = d / two_r;
    // A coincident neighbour covers nothing definite; an arc no wider than delta holds no sample.
    if (d <= kCoincidentFraction * radius || cos_a >= cos_delta_) continue;
    const double sin_a = std::sqrt(1.0 - cos_a * cos_a);
    // v . u_j > cos(a - delta), times d.
    const double threshold = (cos_a * cos_delta_ + sin_a * sin_delta_ + 1e-12) * d;
    const double ox = offset.x(), oy = offset.y();
    for (std::size_t k = 0; k < static_cast<std::size_t>(kSamples); ++k) {
      best[k] = std::max(best[k], cos_[k] * ox + sin_[k] * oy - threshold);
    }
  }
  for (const double b : best) {
    if (!(b > 0.0)) return false;
  }
  return true;
}

}  // namespace meniscus
