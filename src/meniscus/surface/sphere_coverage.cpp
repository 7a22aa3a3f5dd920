#include "meniscus/surface/sphere_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace meniscus {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// A cap is inside a larger one when the angle between axes plus its radius does not exceed the
// larger radius; tested as u_j . u_k >= cos(a_j - a_k) - kContainSlack.
constexpr double kContainSlack = 1e-12;
constexpr double kHuge = 1e300;  // below any margin

// Unit vectors e1, e2 with e1 x e2 = u, from the world axis least parallel to u.
void rim_basis(const Vec<3>& u, Vec<3>& e1, Vec<3>& e2) {
  int k = 0;
  if (std::abs(u[1]) < std::abs(u[k])) k = 1;
  if (std::abs(u[2]) < std::abs(u[k])) k = 2;
  const Vec<3> axis = Vec<3>::Unit(k);
  e1 = axis.cross(u).normalized();
  e2 = u.cross(e1);
}

// oint over phi in [p0, p1] of v x dv on rim (u, cos a, sin a), with dv/dphi; the vector area of
// the uncovered set gains minus half of it (the set lies outside the cap, so its boundary runs
// with phi decreasing).
Vec<3> rim_moment(const SphereCap& c, double p0, double p1) {
  const double cs = c.cos_a * c.sin_a;
  return -cs * ((std::sin(p1) - std::sin(p0)) * c.e1 + (std::cos(p0) - std::cos(p1)) * c.e2) +
         (c.sin_a * c.sin_a * (p1 - p0)) * c.axis;
}

// The cap that the sphere of a neighbour at offset dx, distance d, cuts from i's sphere of
// directions; false when it covers no definite point (coincident or tangent sphere, or d >= 2 r).
bool neighbour_cap(const Vec<3>& dx, double d, double radius, SphereCap& c) {
  const double two_r = 2.0 * radius;
  if (d < kCoverageCoincident * radius || d >= two_r) return false;
  c.cos_a = d / two_r;
  c.sin_a = std::sqrt(std::max(0.0, 1.0 - c.cos_a * c.cos_a));
  if (c.sin_a < kCoverageGapTolerance) return false;  // tangent sphere
  c.axis = dx / d;
  return true;
}

// v's delta-ball lies inside cap c iff angle(v, u) < a - delta, that is v . u > cos(a - delta):
// that cosine plus a slack for rounding; 2 (never exceeded) for a cap no wider than delta or
// with cos a < min_cos_a (one left to another pass).
double hold_threshold(const SphereCap& c, double cos_delta, double sin_delta, double min_cos_a) {
  if (c.cos_a < min_cos_a || c.cos_a >= cos_delta) return 2.0;
  return c.cos_a * cos_delta + c.sin_a * sin_delta + 1e-12;
}

// Raises best[k] to the largest margin v_k . u - cos(a - delta) over the caps of `caps` with
// cos a >= min_cos_a: positive where one of them holds sample k's delta-ball. Branch-free over
// the samples, so that it vectorises.
void hold_samples(const CoverageCertificate& cert, std::span<const SphereCap> caps,
                  double min_cos_a, double* best) {
  const double cd = cert.cos_delta, sd = cert.sin_delta;
  const std::size_t m = cert.x.size();
  const double* x = cert.x.data();
  const double* y = cert.y.data();
  const double* z = cert.z.data();
  // kBlock samples at a time with the caps inside: the block's margins and directions stay in
  // registers over all the caps instead of going through memory once per cap (the loop was 15 %
  // of the 3D drop's detection).
  constexpr std::size_t kBlock = 32;
  std::size_t k0 = 0;
  for (; k0 + kBlock <= m; k0 += kBlock) {
    std::array<double, kBlock> margin;
    std::copy_n(best + k0, kBlock, margin.begin());
    for (const SphereCap& c : caps) {
      const double threshold = hold_threshold(c, cd, sd, min_cos_a);
      if (threshold > 1.0) continue;
      const double ux = c.axis.x(), uy = c.axis.y(), uz = c.axis.z();
      for (std::size_t b = 0; b < kBlock; ++b) {
        const std::size_t k = k0 + b;
        margin[b] = std::max(margin[b], x[k] * ux + y[k] * uy + z[k] * uz - threshold);
      }
    }
    std::copy_n(margin.begin(), kBlock, best + k0);
  }
  for (const SphereCap& c : caps) {  // the last samples, fewer than a block
    const double threshold = hold_threshold(c, cd, sd, min_cos_a);
    if (threshold > 1.0) continue;
    const double ux = c.axis.x(), uy = c.axis.y(), uz = c.axis.z();
    for (std::size_t k = k0; k < m; ++k) {
      best[k] = std::max(best[k], x[k] * ux + y[k] * uy + z[k] * uz - threshold);
    }
  }
}

// Covered, proved by the certificate: no direction, no rim, the exact test skipped.
CoverageResult certified_result() {
  CoverageResult r;
  r.uncovered = false;
  r.certified = true;
  return r;
}

bool all_held(const double* best, std::size_t m) {
  for (std::size_t k = 0; k < m; ++k) {
    if (!(best[k] > 0.0)) return false;
  }
  return true;
}

// True when each sample not yet held (best[k] <= 0) lies, with its delta-ball, inside one of the
// caps with cos a >= min_cos_a. Sample by sample, stopping at the first one no cap holds: on a
// surface particle that comes soon, and the remaining samples of an interior one are few.
// `threshold` is scratch for one value per cap.
bool remaining_held(const CoverageCertificate& cert, std::span<const SphereCap> caps,
                    double min_cos_a, const double* best, double* threshold) {
  const double cd = cert.cos_delta, sd = cert.sin_delta;
  for (std::size_t k = 0; k < caps.size(); ++k)
    threshold[k] = hold_threshold(caps[k], cd, sd, min_cos_a);
  std::size_t last = 0;  // the cap that held the previous sample: neighbours share caps
  for (std::size_t q = 0; q < cert.directions.size(); ++q) {
    if (best[q] > 0.0) continue;
    const Vec<3>& v = cert.directions[q];
    if (v.dot(caps[last].axis) > threshold[last]) continue;
    bool held = false;
    for (std::size_t k = 0; k < caps.size() && !held; ++k) {
      if (v.dot(caps[k].axis) > threshold[k]) {
        held = true;
        last = k;
      }
    }
    if (!held) return false;
  }
  return true;
}

// Whether rim j (with s.bc, s.bs, s.rhs of it against the m kept caps) lies inside the other
// caps with margin. Sample q stands for the rim's arc |phi - phi_q| <= pi / S, whose points lie
// within dlt = sin a_j pi / S of v(phi_q) on the sphere. That ball is inside cap k when
// v(phi_q) . u_k > cos(a_k - dlt); the threshold used, cos a_k + sin a_k dlt (plus a slack for
// rounding), is no smaller (cos a_k >= 0), and is at least 1, so never met, for a cap no wider
// than dlt (cos a + a sin a >= 1 on [0, pi / 2]). A rim so held has no gap wider than the
// rounding of the exact sweep, far below kCoverageGapTolerance: the sweep would add nothing.
bool rim_held(const CoverageCertificate& cert, SphereCoverageScratch& s, std::size_t j,
              std::size_t m) {
  const double dlt = s.kept[j].sin_a * (std::numbers::pi / CoverageCertificate::kRimSamples);
  // v(phi) . u_k = A_k + bc_k cos phi + bs_k sin phi, and rhs_k = cos a_k - A_k.
  for (std::size_t k = 0; k < m; ++k) s.rim_hold[k] = s.rhs[k] + s.ksin[k] * dlt + 1e-12;
  s.rim_hold[j] = kHuge;  // its own rim
  // Eight samples at a time, the caps outside: the inner loop vectorises, and a rim that bounds
  // a gap (most rims of a surface particle) is still given up after its first unheld block.
  constexpr int kBlock = 8;
  static_assert(CoverageCertificate::kRimSamples % kBlock == 0);
  for (int q0 = 0; q0 < CoverageCertificate::kRimSamples; q0 += kBlock) {
    const double* c = cert.rim_cos.data() + q0;
    const double* sn = cert.rim_sin.data() + q0;
    std::array<double, kBlock> best;
    best.fill(-kHuge);
    for (std::size_t k = 0; k < m; ++k) {
      const double bc = s.bc[k], bs = s.bs[k], hold = s.rim_hold[k];
      for (int b = 0; b < kBlock; ++b) best[b] = std::max(best[b], bc * c[b] + bs * sn[b] - hold);
    }
    for (int b = 0; b < kBlock; ++b) {
      if (!(best[b] > 0.0)) return false;
    }
  }
  return true;
}

}  // namespace

CoverageCertificate CoverageCertificate::geodesic(int frequency) {
  const double g = 0.5 * (1.0 + std::sqrt(5.0));
  const Vec<3> ico[12] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                          {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                          {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  CoverageCertificate c;
  const int f = std::max(frequency, 1);
  double largest = 0.0;
  for (const auto& face : faces) {
    const Vec<3> a = ico[face[0]].normalized(), b = ico[face[1]].normalized(),
                 cc = ico[face[2]].normalized();
    auto point = [&](int i, int j) {
      return Vec<3>((i * a + j * b + (f - i - j) * cc).normalized());
    };
    auto circumradius = [](const Vec<3>& p, const Vec<3>& q, const Vec<3>& r) {
      const Vec<3> n = (q - p).cross(r - p).normalized();  // equidistant from p, q, r
      return std::acos(std::min(1.0, std::abs(n.dot(p))));
    };
    for (int i = 0; i <= f; ++i) {
      for (int j = 0; i + j <= f; ++j) {
        const Vec<3> p = point(i, j);
        bool seen = false;  // vertices on shared edges come from several faces
        for (const Vec<3>& q : c.directions) seen = seen || (q - p).squaredNorm() < 1e-20;
        if (!seen) c.directions.push_back(p);
        if (i + j < f)
          largest = std::max(largest, circumradius(p, point(i + 1, j), point(i, j + 1)));
        if (i + j < f - 1) {
          largest = std::max(largest,
                             circumradius(point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)));
        }
      }
    }
  }
  // Every point of a spherical triangle lies within its circumradius of a vertex; the margin
  // absorbs the rounding of the grid and of the dot products.
  c.delta = largest + 1e-6;
  c.cos_delta = std::cos(c.delta);
  c.sin_delta = std::sin(c.delta);
  if (c.directions.size() > kMaxCertificateDirections) {
    throw std::invalid_argument("coverage certificate: frequency " + std::to_string(frequency) +
                                " gives more directions than the scratch holds");
  }
  for (int q = 0; q < kRimSamples; ++q) {
    c.rim_cos[q] = std::cos(kTwoPi * q / kRimSamples);
    c.rim_sin[q] = std::sin(kTwoPi * q / kRimSamples);
  }
  for (const Vec<3>& v : c.directions) {
    c.x.push_back(v.x());
    c.y.push_back(v.y());
    c.z.push_back(v.z());
  }
  return c;
}

void SphereCoverageScratch::reserve(std::size_t neighbours) {
  if (best.size() < kMaxCertificateDirections) best.resize(kMaxCertificateDirections);
  if (caps.size() < neighbours) {
    // A quarter to spare: a drop that compresses a little does not reallocate every step.
    const std::size_t n = neighbours + neighbours / 4;
    caps.resize(n);
    near.resize(n);
    threshold.resize(n);
    kept.resize(n);
    for (auto* v : {&kx, &ky, &kz, &kcos, &ksin, &bc, &bs, &rhs, &rim_hold}) v->resize(n);
    order.resize(n);
    arcs.resize(2 * n);
  }
}

CoverageResult sphere_coverage(const Vec<3>& centre, std::span<const std::uint32_t> neighbours,
                               std::span<const Vec<3>> positions, double radius,
                               SphereCoverageScratch& s, const CoverageCertificate* cert,
                               bool expect_uncovered) {
  CoverageResult result;
  const double two_r = 2.0 * radius;
  const bool prove = cert != nullptr && !expect_uncovered;
  const bool near_first = prove && cert->near_fraction > 0.0;
  if (prove) std::fill(s.best.begin(), s.best.begin() + cert->x.size(), -kHuge);
  if (near_first) {
    // Most interior particles: proved covered by their nearest neighbours alone, before the caps
    // of the farther ones (the larger part of a list to 2 r) are built at all.
    const double near = cert->near_fraction * two_r;
    std::size_t n = 0;
    for (const std::uint32_t j : neighbours) {
      const Vec<3> dx = positions[j] - centre;
      const double d2 = dx.squaredNorm();
      if (d2 < near * near && neighbour_cap(dx, std::sqrt(d2), radius, s.near[n])) ++n;
    }
    hold_samples(*cert, std::span(s.near.data(), n), -1.0, s.best.data());
    if (all_held(s.best.data(), cert->x.size())) {
      return certified_result();
    }
  }
  std::size_t n = 0;
  for (const std::uint32_t j : neighbours) {
    const Vec<3> dx = positions[j] - centre;
    if (neighbour_cap(dx, dx.norm(), radius, s.caps[n])) ++n;
  }
  if (n == 0) return result;  // no neighbour: uncovered, no direction
  if (prove) {
    // The far caps hold what the near ones left. A cap on the boundary between the two passes
    // may be used twice or not at all: either way, a proof found is a proof.
    if (remaining_held(*cert, std::span(s.caps.data(), n), near_first ? cert->near_fraction : -1.0,
                       s.best.data(), s.threshold.data())) {
      return certified_result();
    }
  }

  // Largest caps first (ties by neighbour order), so a cap only needs testing against kept ones.
  for (std::size_t k = 0; k < n; ++k) s.order[k] = {s.caps[k].cos_a, static_cast<std::uint32_t>(k)};
  std::sort(s.order.begin(), s.order.begin() + static_cast<std::ptrdiff_t>(n),
            [](const CapRank& a, const CapRank& b) {
              return a.cos_a < b.cos_a || (a.cos_a == b.cos_a && a.index < b.index);
            });
  std::size_t m = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const SphereCap& c = s.caps[s.order[q].index];
    bool inside = false;
    for (std::size_t p = 0; p < m && !inside; ++p) {
      const SphereCap& big = s.kept[p];
      // cos(a_big - a_c) with a_big >= a_c.
      const double cos_diff = big.cos_a * c.cos_a + big.sin_a * c.sin_a;
      inside = big.axis.dot(c.axis) >= cos_diff - kContainSlack;
    }
    if (!inside) s.kept[m++] = c;
  }
  for (std::size_t k = 0; k < m; ++k) rim_basis(s.kept[k].axis, s.kept[k].e1, s.kept[k].e2);
  result.caps = static_cast<std::uint32_t>(m);

  Vec<3> area = Vec<3>::Zero();  // vector area of the uncovered set, times -2
  double rim = 0.0;              // length of its boundary on the unit sphere
  bool uncovered = false;
  // The kept caps by component, so that each rim meets all of them in one vectorised pass.
  for (std::size_t k = 0; k < m; ++k) {
    s.kx[k] = s.kept[k].axis.x();
    s.ky[k] = s.kept[k].axis.y();
    s.kz[k] = s.kept[k].axis.z();
    s.kcos[k] = s.kept[k].cos_a;
    s.ksin[k] = s.kept[k].sin_a;
  }
  for (std::size_t j = 0; j < m; ++j) {
    const SphereCap& cj = s.kept[j];
    // v(phi) . u_k = A + bc cos phi + bs sin phi > cos a_k, for every cap k at once.
    {
      const double ux = cj.axis.x(), uy = cj.axis.y(), uz = cj.axis.z();
      const double e1x = cj.e1.x(), e1y = cj.e1.y(), e1z = cj.e1.z();
      const double e2x = cj.e2.x(), e2y = cj.e2.y(), e2z = cj.e2.z();
      for (std::size_t k = 0; k < m; ++k) {
        const double a = cj.cos_a * (ux * s.kx[k] + uy * s.ky[k] + uz * s.kz[k]);
        s.bc[k] = cj.sin_a * (e1x * s.kx[k] + e1y * s.ky[k] + e1z * s.kz[k]);
        s.bs[k] = cj.sin_a * (e2x * s.kx[k] + e2y * s.ky[k] + e2z * s.kz[k]);
        s.rhs[k] = s.kcos[k] - a;  // need rho cos(phi - psi) > rhs
      }
    }
    if (cert != nullptr && rim_held(*cert, s, j, m)) {
      ++result.rims_held;  // it adds nothing
      continue;
    }
    std::size_t na = 0;
    bool full = false;
    for (std::size_t k = 0; k < m && !full; ++k) {
      if (k == j) continue;
      const double bc = s.bc[k], bs = s.bs[k], rhs = s.rhs[k];
      // Both tests squared, so the root is taken only for caps that cut the rim (most pairs do
      // not); the components are bounded by 1, so no hypot is needed against overflow.
      const double rho2 = bc * bc + bs * bs;
      if (rhs >= 0.0 && rhs * rhs >= rho2) continue;  // rhs >= rho: rim j misses cap k
      if (rhs < 0.0 && rhs * rhs > rho2) {            // rhs < -rho: rim j inside cap k
        full = true;
        break;
      }
      const double rho = std::sqrt(rho2);
      const double half = std::acos(rhs / rho);
      double lo = std::atan2(bs, bc) - half;
      if (lo < 0.0) lo += kTwoPi;
      if (lo < 0.0) lo += kTwoPi;
      if (lo >= kTwoPi) lo -= kTwoPi;
      const double hi = lo + 2.0 * half;
      if (hi > kTwoPi) {
        s.arcs[na++] = {lo, kTwoPi};
        s.arcs[na++] = {0.0, hi - kTwoPi};
      } else {
        s.arcs[na++] = {lo, hi};
      }
    }
    if (full) continue;
    const double tol_phi = kCoverageGapTolerance / cj.sin_a;
    if (na == 0) {
      uncovered = true;
      area += rim_moment(cj, 0.0, kTwoPi);
      rim += cj.sin_a * kTwoPi;
      continue;
    }
    std::sort(s.arcs.begin(), s.arcs.begin() + static_cast<std::ptrdiff_t>(na),
              [](const RimArc& x, const RimArc& y) {
                return x.begin < y.begin || (x.begin == y.begin && x.end < y.end);
              });
    const double lead = s.arcs[0].begin;  // gap [0, lead) joins the last one across 2 pi
    double reach = s.arcs[0].end;
    for (std::size_t q = 1; q < na; ++q) {
      const RimArc& arc = s.arcs[q];
      if (arc.begin - reach > tol_phi) {
        uncovered = true;
        area += rim_moment(cj, reach, arc.begin);
        rim += cj.sin_a * (arc.begin - reach);
      }
      reach = std::max(reach, arc.end);
    }
    if (lead + (kTwoPi - reach) > tol_phi) {
      uncovered = true;
      area += rim_moment(cj, reach, kTwoPi + lead);
      rim += cj.sin_a * (lead + kTwoPi - reach);
    }
  }
  result.uncovered = uncovered;
  result.rim_length = rim;
  if (uncovered) {
    const double norm = area.norm();
    // The vector area is -area / 2; below this it is rounding (a symmetric uncovered set).
    if (norm > 1e-9) result.outward = -area / norm;
  }
  return result;
}

}  // namespace meniscus
