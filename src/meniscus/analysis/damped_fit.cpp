#include "meniscus/analysis/damped_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "meniscus/core/eigen.hpp"

namespace meniscus {
namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
enum { kA, kGamma, kOmega, kPhase, kOffset };

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kScanSamples = 512;  // the grid scan uses at most this many samples
constexpr int kScanOversampling = 8;       // grid points per 2 pi / record length
constexpr int kMaxIterations = 200;

// The fit works on a normalised problem, so that every parameter is of order one: time
// u = (t - t0) / L in [0, 1] and signal y = (s - mean) / scale. Its parameters are
// (A, g, w, phi, C) of y(u) = A exp(-g u) cos(w u + phi) + C.
struct Problem {
  std::vector<double> u, y;
};

struct Normal {
  Mat5 jtj = Mat5::Zero();
  Vec5 jtr = Vec5::Zero();
  double rss = 0.0;
};

double rss_of(const Problem& pr, const Vec5& p) {
  double rss = 0.0;
  for (std::size_t k = 0; k < pr.u.size(); ++k) {
    const double u = pr.u[k];
    const double r =
        pr.y[k] -
        (p[kA] * std::exp(-p[kGamma] * u) * std::cos(p[kOmega] * u + p[kPhase]) + p[kOffset]);
    rss += r * r;
  }
  return rss;
}

Normal normal_equations(const Problem& pr, const Vec5& p) {
  Normal ne;
  for (std::size_t k = 0; k < pr.u.size(); ++k) {
    const double u = pr.u[k];
    const double e = std::exp(-p[kGamma] * u);
    const double c = std::cos(p[kOmega] * u + p[kPhase]), sn = std::sin(p[kOmega] * u + p[kPhase]);
    const double r = pr.y[k] - (p[kA] * e * c + p[kOffset]);
    Vec5 j;
    j << e * c, -u * p[kA] * e * c, -u * p[kA] * e * sn, -p[kA] * e * sn, 1.0;
    ne.jtj.selfadjointView<Eigen::Lower>().rankUpdate(j);
    ne.jtr += j * r;
    ne.rss += r * r;
  }
  ne.jtj = ne.jtj.selfadjointView<Eigen::Lower>();
  return ne;
}

// Linear least squares of y - c_fixed on a exp(-g u) cos(w u) + b exp(-g u) sin(w u) [+ c] over
// the samples `index`.
struct Linear {
  double a = 0.0, b = 0.0, c = 0.0, rss = 0.0;
};

Linear linear_fit(const Problem& pr, const std::vector<std::size_t>& index, double w, double g,
                  bool with_offset, double c_fixed = 0.0) {
  const int m = with_offset ? 3 : 2;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  double yy = 0.0;
  for (const std::size_t k : index) {
    const double u = pr.u[k], e = g == 0.0 ? 1.0 : std::exp(-g * u), y = pr.y[k] - c_fixed;
    const Eigen::Vector3d row(e * std::cos(w * u), e * std::sin(w * u), 1.0);
    ata += row * row.transpose();
    aty += row * y;
    yy += y * y;
  }
  const Eigen::VectorXd x =
      ata.topLeftCorner(m, m).completeOrthogonalDecomposition().solve(aty.head(m));
  Linear l;
  l.a = x[0];
  l.b = x[1];
  l.c = with_offset ? x[2] : c_fixed;
  // RSS = y.y - 2 x.A^T y + x.A^T A x, which is y.y - x.A^T y at the solution.
  l.rss = std::max(0.0, yy - x.dot(aty.head(m)));
  return l;
}

std::vector<std::size_t> all_indices(std::size_t n, std::size_t from = 0) {
  std::vector<std::size_t> index(n - from);
  for (std::size_t k = from; k < n; ++k) index[k - from] = k;
  return index;
}

double median_spacing(const std::vector<double>& u) {
  std::vector<double> d(u.size() - 1);
  for (std::size_t k = 1; k < u.size(); ++k) d[k - 1] = u[k] - u[k - 1];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// The initial guess (see the header).
Vec5 initial_guess(const Problem& pr) {
  const std::size_t n = pr.u.size();
  const std::size_t m = std::min(n, kScanSamples);
  std::vector<std::size_t> scan(m);
  for (std::size_t k = 0; k < m; ++k) scan[k] = k * (n - 1) / (m - 1);
  // From half a period in the record up to the Nyquist rate of the scanned samples.
  const double w_lo = std::numbers::pi;
  const double w_hi =
      std::numbers::pi / std::max(median_spacing(pr.u), 1.0 / static_cast<double>(m - 1));
  const double step = kTwoPi / kScanOversampling;
  std::vector<double> ws, rs;
  for (double w = w_lo; w <= w_hi; w += step) {
    ws.push_back(w);
    rs.push_back(linear_fit(pr, scan, w, 0.0, true).rss);
  }
  const std::size_t best =
      static_cast<std::size_t>(std::min_element(rs.begin(), rs.end()) - rs.begin());
  double w = ws[best];
  if (best > 0 && best + 1 < ws.size()) {  // the vertex of the parabola through the neighbours
    const double denominator = rs[best - 1] - 2.0 * rs[best] + rs[best + 1];
    if (denominator > 0.0) w += 0.5 * step * (rs[best - 1] - rs[best + 1]) / denominator;
  }
  const auto everything = all_indices(n);
  const double c = linear_fit(pr, everything, w, 0.0, true).c;
  // Damping from the amplitude of each half about the common offset.
  std::vector<std::size_t> first, second;
  double u1 = 0.0, u2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    (pr.u[k] < 0.5 ? first : second).push_back(k);
    (pr.u[k] < 0.5 ? u1 : u2) += pr.u[k];
  }
  u1 /= static_cast<double>(first.size());
  u2 /= static_cast<double>(second.size());
  const Linear h1 = linear_fit(pr, first, w, 0.0, false, c),
               h2 = linear_fit(pr, second, w, 0.0, false, c);
  double g = std::log(std::hypot(h1.a, h1.b) / std::hypot(h2.a, h2.b)) / (u2 - u1);
  if (!std::isfinite(g)) g = 0.0;
  g = std::clamp(g, -5.0, 20.0);  // a guess only: keep exp(-g u) representable
  const Linear l = linear_fit(pr, everything, w, g, true);
  Vec5 p;
  p << std::hypot(l.a, l.b), g, w, std::atan2(-l.b, l.a), l.c;
  return p;
}

struct Solution {
  Vec5 p;
  int iterations = 0;
  bool converged = false;
};

Solution levenberg_marquardt(const Problem& pr, Vec5 p) {
  Solution s;
  Normal ne = normal_equations(pr, p);
  double lambda = 1e-3;
  for (s.iterations = 1; s.iterations <= kMaxIterations; ++s.iterations) {
    if (ne.rss == 0.0) {
      s.converged = true;
      break;
    }
    Mat5 a = ne.jtj;
    for (int i = 0; i < 5; ++i) a(i, i) += lambda * std::max(ne.jtj(i, i), 1e-300);
    const Vec5 delta = a.ldlt().solve(ne.jtr);
    const Vec5 trial = p + delta;
    const double rss = rss_of(pr, trial);
    if (std::isfinite(rss) && rss < ne.rss) {
      const bool small_step = (delta.array().abs() <= 1e-10 * (1.0 + trial.array().abs())).all();
      const bool small_gain = ne.rss - rss <= 1e-14 * ne.rss;
      p = trial;
      ne = normal_equations(pr, p);
      lambda = std::max(lambda / 10.0, 1e-12);
      if (small_step || small_gain) {
        s.converged = true;
        break;
      }
    } else if ((lambda *= 10.0) > 1e12) {
      s.converged = true;  // no step lowers the RSS: a minimum to rounding
      break;
    }
  }
  s.iterations = std::min(s.iterations, kMaxIterations);
  // One representation: A > 0, w > 0, phi in (-pi, pi].
  if (p[kOmega] < 0.0) {
    p[kOmega] = -p[kOmega];
    p[kPhase] = -p[kPhase];
  }
  if (p[kA] < 0.0) {
    p[kA] = -p[kA];
    p[kPhase] += std::numbers::pi;
  }
  s.p = p;
  return s;
}

double wrap_phase(double phi) {
  const double w = std::remainder(phi, kTwoPi);
  return w <= -std::numbers::pi ? w + kTwoPi : w;
}

// (J^T J)^-1 through the unit-diagonal scaling, which keeps the inversion well conditioned
// whatever the parameters' units; NaN where J^T J is singular.
Mat5 inverse_normal_matrix(const Mat5& jtj) {
  const Vec5 d = jtj.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Mat5 scaled = d.asDiagonal() * jtj * d.asDiagonal();
  const Eigen::FullPivLU<Mat5> lu(scaled);
  if (!lu.isInvertible()) return Mat5::Constant(std::numeric_limits<double>::quiet_NaN());
  return d.asDiagonal() * lu.inverse() * d.asDiagonal();
}

void check_input(std::span<const double> t, std::span<const double> s) {
  if (t.size() != s.size()) {
    throw std::invalid_argument(
        fmt::format("damped fit: {} times but {} values", t.size(), s.size()));
  }
  if (t.size() < kDampedFitMinSamples) {
    throw std::invalid_argument(
        fmt::format("damped fit: {} samples, at least {} needed", t.size(), kDampedFitMinSamples));
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(s[k])) {
      throw std::invalid_argument(
          fmt::format("damped fit: sample {} is not finite (t = {}, s = {})", k, t[k], s[k]));
    }
    if (k > 0 && !(t[k] > t[k - 1])) {
      throw std::invalid_argument(
          fmt::format("damped fit: times not strictly increasing at sample {} (t = {})", k, t[k]));
    }
  }
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  if (*hi - *lo <= 1e-14 * std::max(std::abs(*lo), std::abs(*hi))) {
    throw std::invalid_argument(
        fmt::format("damped fit: the signal is constant ({}): no oscillation", *lo));
  }
}

}  // namespace

DampedFit fit_damped_cosine(std::span<const double> t, std::span<const double> s) {
  check_input(t, s);
  const std::size_t n = t.size();
  const double t0 = t[0], length = t[n - 1] - t[0];
  double mean = 0.0;
  for (const double v : s) mean += v / static_cast<double>(n);
  double scale = 0.0;
  for (const double v : s) scale = std::max(scale, std::abs(v - mean));
  Problem pr;
  pr.u.resize(n);
  pr.y.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    pr.u[k] = (t[k] - t0) / length;
    pr.y[k] = (s[k] - mean) / scale;
  }

  const Solution sol = levenberg_marquardt(pr, initial_guess(pr));
  const Vec5& p = sol.p;
  const Normal ne = normal_equations(pr, p);
  const Mat5 cov = ne.rss / static_cast<double>(n - 5) * inverse_normal_matrix(ne.jtj);
  // Back to the physical parameters: A exp(-g u) cos(w u + phi) with u = (t - t0) / L is
  // A exp(g t0 / L) exp(-(g / L) t) cos((w / L) t + phi - w t0 / L); the covariance follows
  // through the Jacobian G of that map.
  const double grow = std::exp(p[kGamma] * t0 / length);
  Mat5 g = Mat5::Zero();
  g(kA, kA) = scale * grow;
  g(kA, kGamma) = scale * p[kA] * grow * t0 / length;
  g(kGamma, kGamma) = 1.0 / length;
  g(kOmega, kOmega) = 1.0 / length;
  g(kPhase, kOmega) = -t0 / length;
  g(kPhase, kPhase) = 1.0;
  g(kOffset, kOffset) = scale;
  const Vec5 sigma = (g * cov * g.transpose()).diagonal().cwiseSqrt();

  DampedFit f;
  f.omega = p[kOmega] / length;
  f.gamma = p[kGamma] / length;
  f.amplitude = scale * p[kA] * grow;
  f.phase = wrap_phase(p[kPhase] - p[kOmega] * t0 / length);
  f.offset = mean + scale * p[kOffset];
  f.omega_sigma = sigma[kOmega];
  f.gamma_sigma = sigma[kGamma];
  f.amplitude_sigma = sigma[kA];
  f.phase_sigma = sigma[kPhase];
  f.offset_sigma = sigma[kOffset];
  f.rms_relative = std::sqrt(ne.rss / static_cast<double>(n)) / p[kA];
  f.samples = n;
  f.periods = p[kOmega] / kTwoPi;
  f.iterations = sol.iterations;
  f.converged = sol.converged;

  if (!(f.periods >= kDampedFitMinPeriods)) {
    throw std::invalid_argument(
        fmt::format("damped fit: the record covers {:.3g} periods of the best fit (omega = {:.6g} "
                    "rad/s), at least {} needed",
                    f.periods, f.omega, kDampedFitMinPeriods));
  }
  if (p[kOmega] * median_spacing(pr.u) > std::numbers::pi) {
    throw std::invalid_argument(fmt::format(
        "damped fit: the best fit (omega = {:.6g} rad/s) is above the sampling's Nyquist rate",
        f.omega));
  }
  if (!(f.amplitude > 2.0 * f.amplitude_sigma)) {
    throw std::invalid_argument(
        fmt::format("damped fit: no significant oscillation (amplitude {:.3g} +- {:.3g})",
                    f.amplitude, f.amplitude_sigma));
  }
  return f;
}

}  // namespace meniscus
