#include "meniscus/surface/arc_coverage.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace meniscus
