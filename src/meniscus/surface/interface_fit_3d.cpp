#include "meniscus/surface/interface_fit_3d.hpp"

#include <algorithm>
#include <cmath>

#include "meniscus/core/eigen.hpp"

namespace meniscus {
namespace {

// Cubic spline shape (kernels/cubic_spline.hpp without its normalisation, which cancels in
// MLS) of q = 2 |x| / R_w, so that the support is |x| < R_w; with its derivatives in q.
struct Weight {
  double w, dw_over_q, d2w;  // omega, omega'(q) / q, omega''(q)
};
Weight weight(double q) {
  if (q >= 2.0) return {0.0, 0.0, 0.0};
  if (q < 1.0) return {1.0 - 1.5 * q * q + 0.75 * q * q * q, -3.0 + 2.25 * q, -3.0 + 4.5 * q};
  const double t = 2.0 - q;
  return {0.25 * t * t * t, -0.75 * t * t / q, 1.5 * t};
}

template <MlsBasis B>
struct Basis;

// Complete polynomial basis of degree D in (x, y): 1; x, y; x^2, xy, y^2; x^3, x^2 y, ...
template <int D>
struct CompleteBasis {
  static constexpr int kTerms = (D + 1) * (D + 2) / 2;
  using V = Eigen::Matrix<double, kTerms, 1>;
  static V at(double x, double y) {
    V p;
    int k = 0;
    for (int deg = 0; deg <= D; ++deg) {
      for (int j = 0; j <= deg; ++j) {
        double m = 1.0;
        for (int e = 0; e < deg - j; ++e) m *= x;
        for (int e = 0; e < j; ++e) m *= y;
        p[k++] = m;
      }
    }
    return p;
  }
  // p_,xx(0) . a, p_,xy(0) . a, p_,yy(0) . a: only the x^2, xy, y^2 terms (indices 3-5).
  static void second(const V& a, double& xx, double& xy, double& yy) {
    xx = 2.0 * a[3];
    xy = a[4];
    yy = 2.0 * a[5];
  }
};

template <>
struct Basis<MlsBasis::kQuadratic> : CompleteBasis<2> {};
template <>
struct Basis<MlsBasis::kCubic> : CompleteBasis<3> {};
template <>
struct Basis<MlsBasis::kQuartic> : CompleteBasis<4> {};
template <>
struct Basis<MlsBasis::kParaboloid> {
  static constexpr int kTerms = 4;
  using V = Eigen::Matrix<double, 4, 1>;
  static V at(double x, double y) { return V(1.0, x, y, x * x + y * y); }
  static void second(const V& a, double& xx, double& xy, double& yy) {
    xx = 2.0 * a[3];
    xy = 0.0;
    yy = 2.0 * a[3];
  }
};

// Weight of a point and its first and second derivatives with respect to the evaluation point,
// at 0: the weight is omega(2 |x - x_I|), so with e = x_I / |x_I| and q = 2 |x_I| the gradient
// is -2 omega'(q) e and the Hessian 4 (omega'' e e^T + omega'/q (I - e e^T)).
struct PointWeight {
  double w, gx, gy, hxx, hxy, hyy;
};
// Local coordinates are of the order of h, so a plain root needs no hypot against overflow
// (hypot was 4 % of a 3D drop's run).
double planar_distance(const Vec<3>& pt) { return std::sqrt(pt.x() * pt.x() + pt.y() * pt.y()); }

// The face tests compare coverage directions. Their bounds stay clear of 90 degrees, where a
// cube's faces meet exactly on the lattice it starts from: there the dot product is zero but
// for round-off, which differs between particles that mirror each other, and a bound at 0 made
// the cube lose the symmetry of its axes in its first step (tests/drop_dynamics_test.cpp).
// Bounds a hair off 0 (+-1e-9, the perpendicular face in the fit and out of the plane, or out
// of both) keep the symmetry too, but let the cube come apart at 0.72 ms; these bounds carry it
// to its end. The far side of a thin sheet faces the other way.
constexpr double kSameFaceCosine = 0.5;  // the plane's neighbours: within 60 degrees
constexpr double kFarSideCosine = -0.5;  // left out of the fit: more than 120 degrees from z'

PointWeight point_weight(const Vec<3>& pt) {
  const double r = planar_distance(pt);
  const double q = 2.0 * r;
  const Weight w = weight(q);
  PointWeight pw{w.w, 0.0, 0.0, 4.0 * w.d2w, 0.0, 4.0 * w.d2w};
  if (r > 0.0 && w.w > 0.0) {
    const double ex = pt.x() / r, ey = pt.y() / r;
    const double dw = w.dw_over_q * q;  // omega'(q)
    pw.gx = -2.0 * dw * ex;
    pw.gy = -2.0 * dw * ey;
    const double radial = 4.0 * w.d2w, tangential = 4.0 * w.dw_over_q;
    pw.hxx = radial * ex * ex + tangential * (1.0 - ex * ex);
    pw.hxy = (radial - tangential) * ex * ey;
    pw.hyy = radial * ey * ey + tangential * (1.0 - ey * ey);
  }
  return pw;
}

template <MlsBasis B>
MlsFit fit(std::span<const Vec<3>> points, MlsDerivatives kind, double min_rcond) {
  using Bs = Basis<B>;
  constexpr int M = Bs::kTerms;
  using V = typename Bs::V;
  using Mm = Eigen::Matrix<double, M, M>;
  MlsFit out;
  if (points.size() < static_cast<std::size_t>(M)) return out;
  // Eqs 38-39 at x = 0: A = sum w p p^T, b = B z = sum w z p.
  Mm a0 = Mm::Zero();
  V b0 = V::Zero();
  for (const Vec<3>& pt : points) {
    const double w = weight(2.0 * planar_distance(pt)).w;
    if (w <= 0.0) continue;
    const V p = Bs::at(pt.x(), pt.y());
    a0.template selfadjointView<Eigen::Lower>().rankUpdate(p, w);
    b0 += (w * pt.z()) * p;
  }
  a0.template triangularView<Eigen::StrictlyUpper>() = a0.transpose();
  // Jacobi scaling: D A D has a unit diagonal, so its condition number measures the geometry of
  // the points rather than the units of the monomials. A monomial the points do not sample
  // (x'y' on a stencil whose points all lie on the two axes, a symmetric face's) has a diagonal
  // of round-off, which the scaling would lift to 1 and the solve turn into a coefficient of
  // 1e17: such a basis is refused, and the next, smaller one is tried. The points are in units
  // of the support, so a sampled monomial's mean square is far above kUnsampled.
  constexpr double kUnsampled = 1e-12;
  V scale;
  for (int k = 0; k < M; ++k) {
    if (!(a0(k, k) > kUnsampled * a0(0, 0))) return out;
    scale[k] = 1.0 / std::sqrt(a0(k, k));
  }
  const Mm scaled = scale.asDiagonal() * a0 * scale.asDiagonal();
  // Cholesky, then the exact 1-norm condition number from the inverse (M^3 flops, cheaper than
  // an eigen-decomposition): an ill-conditioned matrix shows a huge inverse and is refused.
  const Eigen::LLT<Mm> llt(scaled);
  if (llt.info() != Eigen::Success) return out;
  const Mm inverse = llt.solve(Mm::Identity());
  const double norm = scaled.cwiseAbs().colwise().sum().maxCoeff();
  const double inverse_norm = inverse.cwiseAbs().colwise().sum().maxCoeff();
  out.rcond = norm > 0.0 && inverse_norm > 0.0 ? 1.0 / (norm * inverse_norm) : 0.0;
  if (!(out.rcond >= min_rcond) || !std::isfinite(inverse_norm)) return out;
  auto solve = [&](const V& rhs) -> V {
    return scale.asDiagonal() * llt.solve(scale.asDiagonal() * rhs);
  };
  const V a = solve(b0);  // Eq 40
  HeightDerivatives& d = out.d;
  double sxx, sxy, syy;
  Bs::second(a, sxx, sxy, syy);
  d.f = a[0];
  if (kind == MlsDerivatives::kDiffuse) {
    d.fx = a[1];
    d.fy = a[2];
    d.fxx = sxx;
    d.fxy = sxy;
    d.fyy = syy;
  } else {
    // Eqs 44-47, derived from Eqs 42-43 by differentiating A a = b:
    //   A a_,k = b_,k - A_,k a = sum w_,k r p,               r = z - p . a
    //   A a_,kl = b_,kl - A_,k a_,l - A_,l a_,k - A_,kl a
    //           = sum (w_,kl r - w_,k p . a_,l - w_,l p . a_,k) p,
    // vector sums over the points, so A_,k and A_,kl are never formed.
    V rx = V::Zero(), ry = V::Zero();
    for (const Vec<3>& pt : points) {
      const PointWeight w = point_weight(pt);
      if (w.w <= 0.0) continue;
      const V p = Bs::at(pt.x(), pt.y());
      const double r = pt.z() - p.dot(a);
      rx += (w.gx * r) * p;
      ry += (w.gy * r) * p;
    }
    const V da_x = solve(rx), da_y = solve(ry);
    V rxx = V::Zero(), rxy = V::Zero(), ryy = V::Zero();
    for (const Vec<3>& pt : points) {
      const PointWeight w = point_weight(pt);
      if (w.w <= 0.0) continue;
      const V p = Bs::at(pt.x(), pt.y());
      const double r = pt.z() - p.dot(a), px = p.dot(da_x), py = p.dot(da_y);
      rxx += (w.hxx * r - 2.0 * w.gx * px) * p;
      rxy += (w.hxy * r - w.gx * py - w.gy * px) * p;
      ryy += (w.hyy * r - 2.0 * w.gy * py) * p;
    }
    const V da_xx = solve(rxx), da_xy = solve(rxy), da_yy = solve(ryy);
    // p(0) = e_0, p_,x(0) = e_1, p_,y(0) = e_2.
    d.fx = a[1] + da_x[0];
    d.fy = a[2] + da_y[0];
    d.fxx = sxx + 2.0 * da_x[1] + da_xx[0];
    d.fxy = sxy + da_y[1] + da_x[2] + da_xy[0];
    d.fyy = syy + 2.0 * da_y[2] + da_yy[0];
  }
  out.ok = std::isfinite(d.fx) && std::isfinite(d.fy) && std::isfinite(d.fxx) &&
           std::isfinite(d.fxy) && std::isfinite(d.fyy);
  return out;
}

}  // namespace

MlsFit mls_height_fit(std::span<const Vec<3>> points, MlsBasis basis, MlsDerivatives kind,
                      double min_rcond) {
  switch (basis) {
    case MlsBasis::kParaboloid:
      return fit<MlsBasis::kParaboloid>(points, kind, min_rcond);
    case MlsBasis::kQuadratic:
      return fit<MlsBasis::kQuadratic>(points, kind, min_rcond);
    case MlsBasis::kCubic:
      return fit<MlsBasis::kCubic>(points, kind, min_rcond);
    case MlsBasis::kQuartic:
      return fit<MlsBasis::kQuartic>(points, kind, min_rcond);
  }
  return {};
}

Vec<3> height_normal(const HeightDerivatives& d) {
  // Eq 50: r_x x r_y / |r_x x r_y|, with z' pointing out of the liquid.
  return Vec<3>(-d.fx, -d.fy, 1.0) / std::sqrt(1.0 + d.fx * d.fx + d.fy * d.fy);
}

double height_total_curvature(const HeightDerivatives& d) {
  // Eq 59 gives H; the force needs k1 + k2 = 2H (NOTES.md), and with z' outward a drop has
  // f_xx < 0, so the convex-positive total curvature is -2H.
  const double g = 1.0 + d.fx * d.fx + d.fy * d.fy;
  const double num =
      (1.0 + d.fx * d.fx) * d.fyy - 2.0 * d.fx * d.fy * d.fxy + (1.0 + d.fy * d.fy) * d.fxx;
  return -num / (g * std::sqrt(g));
}

LocalFrame frame_about(const Vec<3>& z_axis) {
  LocalFrame f;
  const double len = z_axis.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return f;
  const Vec<3> z = z_axis / len;
  // Eq 25 with the world axis least parallel to z' (never a near-zero cross product).
  int k = 0;
  if (std::abs(z[1]) < std::abs(z[k])) k = 1;
  if (std::abs(z[2]) < std::abs(z[k])) k = 2;
  const Vec<3> x = Vec<3>::Unit(k).cross(z).normalized();
  const Vec<3> y = z.cross(x);  // Eq 26 (already unit)
  f.axes.row(0) = x.transpose();
  f.axes.row(1) = y.transpose();
  f.axes.row(2) = z.transpose();
  f.valid = true;
  return f;
}

Vec<3> surface_plane_normal(std::span<const Vec<3>> points, const Vec<3>& side) {
  if (points.size() < 3) return Vec<3>::Zero();
  Vec<3> mean = Vec<3>::Zero();
  for (const Vec<3>& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Mat<3> covariance = Mat<3>::Zero();
  for (const Vec<3>& p : points) covariance.noalias() += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat<3>> eigen(covariance);  // eigenvalues ascending
  if (eigen.info() != Eigen::Success) return Vec<3>::Zero();
  // A line of points has two near-zero eigenvalues: its plane is undetermined.
  if (!(eigen.eigenvalues()(1) > 1e-6 * eigen.eigenvalues()(2))) return Vec<3>::Zero();
  Vec<3> normal = eigen.eigenvectors().col(0);
  if (normal.dot(side) < 0.0) normal = -normal;
  return normal;
}

LocalFrame local_frame(const Vec<3>& particle, const Vec<3>& origin, const Vec<3>& fallback,
                       double h) {
  const Vec<3> z = particle - origin;  // Eq 24
  if (z.norm() > 1e-6 * h) return frame_about(z);
  LocalFrame f = frame_about(fallback);
  f.from_detection = f.valid;
  return f;
}

FitParams fit_params(Reconstruction reconstruction, double h) {
  FitParams p;
  p.h = h;
  p.min_rcond = 1e-6;
  if (reconstruction != Reconstruction::kHighOrder) {  // kLeastSquares is the paper's MLS in 3D
    p.basis = MlsBasis::kQuadratic;
    p.support = 3.0 * h;
  } else {
    p.basis = MlsBasis::kQuartic;
    p.support = 4.0 * h;
    p.refine_frame = true;
  }
  p.wide_support = p.support;
  return p;
}

double reconstruction_radius(Reconstruction reconstruction, double h) {
  return std::max(2.0 * h, fit_params(reconstruction, h).support);
}

void InterfaceFitScratch::reserve(std::size_t neighbours) {
  if (local.size() < neighbours + 1) {
    const std::size_t n = neighbours + 1 + neighbours / 4;  // a quarter to spare, as above
    local.resize(n);
    scaled.resize(n);
    distance.resize(n);
  }
}

InterfaceFit fit_interface_3d(std::size_t i, std::span<const Vec<3>> positions,
                              std::span<const std::uint8_t> surface,
                              std::span<const Vec<3>> detection_normal,
                              std::span<const std::uint32_t> neighbours, const FitParams& params,
                              InterfaceFitScratch& s) {
  InterfaceFit out;
  out.normal = detection_normal[i];
  const Vec<3> xi = positions[i];
  const double h = params.h;
  // Eqs 21-23: O' over the neighbours within the support 2h.
  Vec<3> sum = Vec<3>::Zero();
  std::size_t count = 0;
  const double support2 = 4.0 * h * h;
  for (const std::uint32_t j : neighbours) {
    if ((positions[j] - xi).squaredNorm() < support2) {
      sum += positions[j];
      ++count;
    }
  }
  const Vec<3> origin = count > 0 ? Vec<3>(sum / static_cast<double>(count)) : xi;
  LocalFrame frame = local_frame(xi, origin, detection_normal[i], h);
  if (!frame.valid) return out;
  if (params.plane_frame_below_cosine > -1.5) {
    // The particle and its surface neighbours of the same face within 2h; the plane's normal
    // on the side z' (or the coverage direction) points to.
    std::size_t m = 0;
    s.local[m++] = xi;
    for (const std::uint32_t j : neighbours) {
      if (surface[j] && (positions[j] - xi).squaredNorm() < support2 &&
          detection_normal[j].dot(detection_normal[i]) > kSameFaceCosine) {
        s.local[m++] = positions[j];
      }
    }
    const Vec<3> side = frame.from_detection ? detection_normal[i] : Vec<3>(xi - origin);
    const Vec<3> normal = surface_plane_normal(std::span<const Vec<3>>(s.local.data(), m), side);
    const Vec<3> z = frame.axes.row(2).transpose();
    if (normal.squaredNorm() > 0.0 && normal.dot(z) < params.plane_frame_below_cosine) {
      frame.axes = frame_about(normal).axes;
    }
  }

  const double reach = std::max(params.support, params.wide_support);
  std::size_t n = 0;
  // The particle and its surface neighbours within the widest stencil, in the local frame
  // (Eqs 27-29, origin at the particle: a shift of z' leaves every derivative unchanged).
  auto gather = [&]() {
    const Vec<3> ez = frame.axes.row(2).transpose();
    n = 0;
    s.local[n] = Vec<3>::Zero();
    s.distance[n++] = 0.0;
    for (const std::uint32_t j : neighbours) {
      if (!surface[j]) continue;
      const Vec<3> dx = positions[j] - xi;
      const double d = dx.norm();
      if (d >= reach) continue;
      if (detection_normal[j].dot(ez) < kFarSideCosine) continue;  // the far side of a sheet
      s.local[n] = frame.axes * dx;
      s.distance[n++] = d;
    }
  };
  // Stencil of 3D radius `support`, scaled by it; returns the number of points.
  auto stencil = [&](double support) {
    std::size_t m = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (s.distance[k] < support) s.scaled[m++] = s.local[k] / support;
    }
    return m;
  };
  auto attempt = [&](MlsBasis basis, double support, bool first) {
    const std::size_t m = stencil(support);
    const MlsFit f = mls_height_fit(std::span<const Vec<3>>(s.scaled.data(), m), basis,
                                    params.derivatives, params.min_rcond);
    if (!f.ok) return false;
    HeightDerivatives d = f.d;  // from units of R_w to metres
    d.fxx /= support;
    d.fxy /= support;
    d.fyy /= support;
    out.normal = frame.axes.transpose() * height_normal(d);
    out.curvature = height_total_curvature(d);
    out.status = first && !frame.from_detection ? FitStatus::kOk : FitStatus::kFallback;
    out.basis = basis;
    out.points = static_cast<std::uint32_t>(m);
    out.rcond = f.rcond;
    return true;
  };
  auto chain = [&]() {
    const bool wider = params.wide_support > params.support * (1.0 + 1e-9);
    bool first = true;
    for (int b = static_cast<int>(params.basis); b >= static_cast<int>(MlsBasis::kQuadratic); --b) {
      const auto basis = static_cast<MlsBasis>(b);
      if (attempt(basis, params.support, first)) return true;
      first = false;
      if (wider && attempt(basis, params.wide_support, false)) return true;
    }
    return attempt(MlsBasis::kParaboloid, reach, first);
  };

  gather();
  if (!chain()) {
    out.status = FitStatus::kFailed;
    out.normal = detection_normal[i];
    out.curvature = 0.0;
    return out;
  }
  if (params.refine_frame) {
    // A second fit in the frame of the first normal: the tilt of z' from the normal is what
    // lets the cubic part of the surface into the second derivatives.
    const InterfaceFit first = out;
    frame.axes = frame_about(first.normal).axes;
    gather();
    if (!chain())
      out = first;
    else if (first.status != FitStatus::kOk)
      out.status = first.status;
  }
  return out;
}

}  // namespace meniscus
