#include "meniscus/surface/interface_fit_2d.hpp"

#include <algorithm>
#include <cmath>

#include "meniscus/core/eigen.hpp"

namespace meniscus {

void lagrange_weights_at_zero(const double* z, int n, double (*c)[3]) {
  // Fornberg's recursion (Math. Comp. 51, 1988) for the evaluation point 0, derivatives 0..2.
  for (int k = 0; k < n; ++k) c[k][0] = c[k][1] = c[k][2] = 0.0;
  double c1 = 1.0;
  double c4 = z[0];
  c[0][0] = 1.0;
  for (int i = 1; i < n; ++i) {
    const int mn = std::min(i, 2);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = z[i];
    for (int j = 0; j < i; ++j) {
      const double c3 = z[i] - z[j];
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) c[i][k] = c1 * (k * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
        c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
      }
      for (int k = mn; k >= 1; --k) c[j][k] = (c4 * c[j][k] - k * c[j][k - 1]) / c3;
      c[j][0] = c4 * c[j][0] / c3;
    }
    c1 = c2;
  }
}

namespace {

struct Derivatives {
  double d1 = 0.0;
  double d2 = 0.0;
};

// Eqs 16-17 differentiated at the particle (0, 0): the interpolant through it and `points`.
Derivatives interpolate(const StencilPoint* const* points, int n) {
  double z[kMaxStencil];
  double y[kMaxStencil];
  z[0] = 0.0;
  y[0] = 0.0;
  for (int k = 0; k < n; ++k) {
    z[k + 1] = points[k]->x;
    y[k + 1] = points[k]->y;
  }
  double c[kMaxStencil][3];
  lagrange_weights_at_zero(z, n + 1, c);
  Derivatives d;
  for (int k = 1; k <= n; ++k) {  // y[0] = 0 contributes nothing
    d.d1 += c[k][1] * y[k];
    d.d2 += c[k][2] * y[k];
  }
  return d;
}

// Up to `count` points on one side (sign +1: x' > 0), nearest first, each at least the
// abscissa gap beyond the previous one. `sorted` is ordered by |x'|.
int pick_side(std::span<const StencilPoint> sorted, double sign, int count, double gap,
              const StencilPoint** out) {
  int picked = 0;
  double last = 0.0;
  for (const StencilPoint& p : sorted) {
    if (picked == count) break;
    if (p.x * sign <= 0.0) continue;
    const double a = std::abs(p.x);
    if (picked > 0 && a < last + gap) continue;  // repeated abscissa: take the next candidate
    out[picked++] = &p;
    last = a;
  }
  return picked;
}

// Weighted least-squares parabola y = a x + b x^2 through the particle and all `points`.
// False when fewer than two distinct abscissae make it ill-posed.
bool least_squares_parabola(std::span<const StencilPoint> points, double gap, Derivatives& d) {
  if (points.size() < 2) return false;
  double lo = points[0].x, hi = points[0].x;
  double m11 = 0.0, m12 = 0.0, m22 = 0.0, r1 = 0.0, r2 = 0.0;
  for (const StencilPoint& p : points) {
    lo = std::min(lo, p.x);
    hi = std::max(hi, p.x);
    const double x2 = p.x * p.x;
    m11 += p.weight * x2;
    m12 += p.weight * x2 * p.x;
    m22 += p.weight * x2 * x2;
    r1 += p.weight * p.x * p.y;
    r2 += p.weight * x2 * p.y;
  }
  if (hi - lo < gap) return false;
  const double det = m11 * m22 - m12 * m12;
  if (!(det > 0.0)) return false;
  d.d1 = (m22 * r1 - m12 * r2) / det;
  d.d2 = 2.0 * (m11 * r2 - m12 * r1) / det;
  return true;
}

// Weighted least-squares quadratic y = c0 + c1 x + c2 x^2 through the particle (weight 1) and
// `points`, with the offset c0 free: the particle's own position error is averaged with its
// neighbours' instead of pinning the curve. False when the points do not span three abscissae
// well enough for a conditioned fit.
bool least_squares_quadratic(std::span<const StencilPoint> points, double h, Derivatives& d) {
  if (points.size() < 2) return false;
  // Abscissae scaled by h so the normal matrix is O(1).
  double s0 = 1.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, t0 = 0.0, t1 = 0.0, t2 = 0.0;
  int left = 0, right = 0;
  for (const StencilPoint& p : points) {
    const double x = p.x / h, y = p.y / h, w = p.weight;
    const double x2 = x * x;
    s0 += w;
    s1 += w * x;
    s2 += w * x2;
    s3 += w * x2 * x;
    s4 += w * x2 * x2;
    t0 += w * y;
    t1 += w * x * y;
    t2 += w * x2 * y;
    (p.x < 0.0 ? left : right) += 1;
  }
  if (left == 0 || right == 0) return false;  // extrapolation: leave it to the other fits
  Eigen::Matrix3d m;
  m << s0, s1, s2, s1, s2, s3, s2, s3, s4;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(m);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const Eigen::Vector3d diag = ldlt.vectorD();
  if (!(diag.minCoeff() > 1e-8 * diag.maxCoeff())) return false;
  const Eigen::Vector3d c = ldlt.solve(Eigen::Vector3d(t0, t1, t2));
  d.d1 = c[1];
  d.d2 = 2.0 * c[2] / h;
  return true;
}

// Least-squares weight of the Lagrange fallback, (1 - (d / 2h)^2)^2.
double support_weight(double d2, double support2) {
  const double q = 1.0 - d2 / support2;
  return q * q;
}

// The cubic spline's shape (kernels/cubic_spline.hpp without its normalisation) at q = 2 d / R,
// zero from d = R: the weight of the least-squares fit, as the 3D MLS weighs its points.
double cubic_shape(double q) {
  if (q >= 2.0) return 0.0;
  if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
  const double t = 2.0 - q;
  return 0.25 * t * t * t;
}

// Eq 18, signed; Eqs 19-20: the outward normal (-P', 1) rotated back.
InterfaceFit finish(InterfaceFit fit, const Derivatives& d, const Vec<2>& ex, const Vec<2>& ey) {
  const double g = 1.0 + d.d1 * d.d1;
  fit.curvature = -d.d2 / (g * std::sqrt(g));
  fit.normal = ((-d.d1) * ex + ey) / std::sqrt(g);
  return fit;
}

}  // namespace

InterfaceFit fit_interface_2d(const ParticleStore<2>& store, std::size_t i,
                              std::span<const std::uint32_t> neighbours, double h,
                              Reconstruction method, const Vec<2>& detection_direction,
                              std::vector<StencilPoint>& buffer, std::span<const Vec<2>> face) {
  InterfaceFit fit;
  fit.normal = detection_direction;
  const Vec<2> xi = store.position[i];
  const double support2 = 4.0 * h * h;

  // Eqs 9-10: O' - x_i, the mean offset of the neighbours within the support.
  Vec<2> mean = Vec<2>::Zero();
  int count = 0;
  for (const std::uint32_t j : neighbours) {
    const Vec<2> d = store.position[j] - xi;
    if (d.squaredNorm() < support2) {
      mean += d;
      ++count;
    }
  }
  if (count == 0) return fit;
  mean /= count;

  // Eqs 11-15: y' from O' to the particle; e_x' = e_y' turned by -90 degrees.
  Vec<2> ey = -mean;
  const double offset = ey.norm();
  if (offset > kDegenerateOffset * h) {
    ey /= offset;
  } else if (detection_direction.squaredNorm() > 0.25) {
    ey = detection_direction.normalized();  // symmetric neighbourhood (a straight filament)
  } else {
    return fit;
  }
  const Vec<2> ex(ey.y(), -ey.x());

  // Usable surface neighbours within the stencil's reach, in the local frame.
  const bool least_squares = method == Reconstruction::kLeastSquares;
  const double reach = least_squares ? kLeastSquaresReach * h : 2.0 * h;
  const double gap = kMinAbscissaGap * h;
  buffer.clear();
  for (const std::uint32_t j : neighbours) {
    if (!store.surface[j]) continue;
    // The other face of a thin sheet or filament is not this face's curve.
    if (!face.empty() && face[j].dot(ey) < 0.0) continue;
    const Vec<2> d = store.position[j] - xi;
    const double d2 = d.squaredNorm();
    if (d2 >= reach * reach) continue;
    StencilPoint p;
    p.x = d.dot(ex);
    p.y = d.dot(ey);
    if (std::abs(p.x) < gap) continue;  // at the particle's own abscissa
    p.distance2 = d2;
    p.weight = least_squares ? cubic_shape(2.0 * std::sqrt(d2) / reach) / cubic_shape(0.0)
                             : support_weight(d2, support2);
    p.index = j;
    buffer.push_back(p);
  }
  std::sort(buffer.begin(), buffer.end(), [](const StencilPoint& a, const StencilPoint& b) {
    const double ax = std::abs(a.x), bx = std::abs(b.x);
    return ax < bx || (ax == bx && a.index < b.index);
  });

  Derivatives d;
  if (least_squares) {
    if (least_squares_quadratic(buffer, h, d)) {
      fit.status = FitStatus::kOk;
      return finish(fit, d, ex, ey);
    }
    // The Lagrange fits below, on the kernel support as for the other methods.
    std::erase_if(buffer, [&](const StencilPoint& p) { return p.distance2 >= support2; });
    for (StencilPoint& p : buffer) p.weight = support_weight(p.distance2, support2);
  }

  const int per_side = method == Reconstruction::kHighOrder ? 2 : 1;
  const StencilPoint* left[2];
  const StencilPoint* right[2];
  const int nl = pick_side(buffer, -1.0, per_side, gap, left);
  const int nr = pick_side(buffer, +1.0, per_side, gap, right);

  if (nl >= 1 && nr >= 1) {
    // Interpolation: 3 points (kPaper), 5 points (kHighOrder), 4 points when one side of the
    // high-order stencil is short.
    const StencilPoint* points[kMaxStencil - 1];
    int n = 0;
    for (int k = 0; k < nl; ++k) points[n++] = left[k];
    for (int k = 0; k < nr; ++k) points[n++] = right[k];
    d = interpolate(points, n);
    const bool full = nl == per_side && nr == per_side && method != Reconstruction::kLeastSquares;
    fit.status = full ? FitStatus::kOk : FitStatus::kFallback;
  } else if (least_squares_parabola(buffer, gap, d)) {
    fit.status = FitStatus::kFallback;  // all surface neighbours on one side (a tip, a pair)
  } else {
    return fit;  // kFailed: fewer than two usable surface neighbours
  }

  return finish(fit, d, ex, ey);
}

}  // namespace meniscus
