#include "meniscus/analysis/inviscid_drop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "meniscus/analysis/damped_fit.hpp"
#include "meniscus/analysis/theory.hpp"
#include "meniscus/core/eigen.hpp"

namespace meniscus {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kPi = std::numbers::pi;

// The grid and its operators, fixed for a dimension: values at the nodes in, values out.
struct Grid {
  int dimension = 2;
  int nodes = 0, harmonics = 0;
  VectorXd theta, cos_theta, sin_theta;
  MatrixXd d1, d2, filter;  // d/dtheta, d2/dtheta2 and the filter, by cosine series
  VectorXd weight;          // integral over theta in (0, pi): sum_k weight_k f_k
  MatrixXd y, dy;           // Y_n(theta_k) and dY_n / dtheta at (k, n)

  Grid(int dim, const InviscidDropResolution& res)
      : dimension(dim), nodes(res.nodes), harmonics(res.harmonics) {
    const int n = nodes;
    theta.resize(n);
    for (int k = 0; k < n; ++k) theta[k] = kPi * (k + 0.5) / n;
    cos_theta = theta.array().cos();
    sin_theta = theta.array().sin();
    // Cosine series c_m, m = 0 .. n-1: f_k = sum_m c_m cos(m theta_k), inverted exactly by the
    // discrete cosine transform on these nodes.
    MatrixXd to_series(n, n), value(n, n), slope(n, n), curve(n, n);
    for (int m = 0; m < n; ++m) {
      for (int k = 0; k < n; ++k) {
        const double c = std::cos(m * theta[k]);
        to_series(m, k) = (m == 0 ? 1.0 : 2.0) / n * c;
        value(k, m) = c;
        slope(k, m) = -m * std::sin(m * theta[k]);
        curve(k, m) = -double(m) * m * c;
      }
    }
    d1 = slope * to_series;
    d2 = curve * to_series;
    VectorXd damping(n);
    for (int m = 0; m < n; ++m) damping[m] = std::exp(-36.0 * std::pow(m / (n - 1.0), 36));
    filter = value * damping.asDiagonal() * to_series;
    // 2D: integral of cos(m theta) over (0, pi) is pi for m = 0 and zero otherwise.
    // 3D: with the sin(theta) of the volume element, (1 + (-1)^m) / (1 - m^2), zero for m = 1.
    VectorXd series_integral = VectorXd::Zero(n);
    for (int m = 0; m < n; ++m) {
      if (dim == 2)
        series_integral[m] = m == 0 ? kPi : 0.0;
      else if (m != 1)
        series_integral[m] = (1.0 + (m % 2 == 0 ? 1.0 : -1.0)) / (1.0 - double(m) * m);
    }
    weight = VectorXd::Zero(n);  // a loop: see volume()
    for (int k = 0; k < n; ++k)
      for (int m = 0; m < n; ++m) weight[k] += to_series(m, k) * series_integral[m];

    y.resize(n, harmonics);
    dy.resize(n, harmonics);
    for (int k = 0; k < n; ++k) {
      const double mu = cos_theta[k], s = sin_theta[k];
      double p_prev = 1.0, p = mu;  // Legendre P_0, P_1 (3D)
      for (int h = 0; h < harmonics; ++h) {
        if (dim == 2) {
          y(k, h) = std::cos(h * theta[k]);
          dy(k, h) = -h * std::sin(h * theta[k]);
          continue;
        }
        if (h == 0) {
          y(k, 0) = 1.0;
          dy(k, 0) = 0.0;
          continue;
        }
        if (h > 1) {  // (h) P_h = (2h - 1) mu P_(h-1) - (h - 1) P_(h-2)
          const double next = ((2.0 * h - 1.0) * mu * p - (h - 1.0) * p_prev) / h;
          p_prev = p;
          p = next;
        }
        y(k, h) = p;
        // dP_h / dtheta = -sin(theta) P_h'(mu), (1 - mu^2) P_h' = h (P_(h-1) - mu P_h).
        dy(k, h) = -h * (p_prev - mu * p) / s;
      }
    }
  }

  // Total curvature of the boundary r = R(theta): the meridian's, plus in 3D the azimuthal one.
  double curvature(double r, double r1, double r2, double sin_t, double cos_t) const {
    const double q = r * r + r1 * r1;
    const double meridian = (r * r + 2.0 * r1 * r1 - r * r2) / std::pow(q, 1.5);
    if (dimension == 2) return meridian;
    return meridian + (1.0 - r1 * cos_t / (r * sin_t)) / std::sqrt(q);
  }

  // Integrals over the nodes as plain sums (Eigen's expressions here draw GCC 12's false
  // -Wmaybe-uninitialized from its AVX-512 headers).
  double volume(const VectorXd& r) const {
    double v = 0.0;
    for (int k = 0; k < nodes; ++k) {
      // 2D: the area, the integral of R^2 / 2 over 2 pi; 3D: 2 pi R^3 / 3 sin(theta) over pi.
      v += weight[k] * (dimension == 2 ? r[k] * r[k] : 2.0 * kPi / 3.0 * r[k] * r[k] * r[k]);
    }
    return v;
  }

  // Surface energy (sigma = 1) plus kinetic energy (rho = 1), the latter by Green's identity,
  // 1/2 of the boundary integral of Phi dphi/dn, where dphi/dn dS = dR/dt R^(dim-1) dtheta
  // (times sin(theta) d(azimuth) in 3D).
  double energy(const VectorXd& r, const VectorXd& phi, const VectorXd& dr) const {
    const VectorXd r1 = d1 * r;
    double e = 0.0;
    for (int k = 0; k < nodes; ++k) {
      const double arc = std::sqrt(r[k] * r[k] + r1[k] * r1[k]);
      e += weight[k] * (dimension == 2
                            ? 2.0 * arc + phi[k] * r[k] * dr[k]
                            : 2.0 * kPi * r[k] * arc + kPi * phi[k] * r[k] * r[k] * dr[k]);
    }
    return e;
  }

  // moment_xx - moment_yy per volume.
  double mode2(const VectorXd& r) const {
    double m = 0.0;
    for (int k = 0; k < nodes; ++k) {
      const double r4 = r[k] * r[k] * r[k] * r[k];
      if (dimension == 2) {
        m += weight[k] * 0.5 * r4 * std::cos(2.0 * theta[k]);
      } else {
        const double c2 = cos_theta[k] * cos_theta[k], s2 = sin_theta[k] * sin_theta[k];
        m += weight[k] * kPi / 5.0 * r4 * r[k] * (2.0 * c2 - s2);
      }
    }
    return m / volume(r);
  }
};

struct State {
  VectorXd r, phi;
};

State rates(const Grid& g, const State& s, MatrixXd& basis) {
  const int n = g.nodes;
  for (int k = 0; k < n; ++k) {
    double rn = 1.0;
    for (int h = 0; h < g.harmonics; ++h, rn *= s.r[k]) basis(k, h) = rn * g.y(k, h);
  }
  const VectorXd a = basis.colPivHouseholderQr().solve(s.phi);
  const VectorXd r1 = g.d1 * s.r, r2 = g.d2 * s.r;
  State out{VectorXd(n), VectorXd(n)};
  for (int k = 0; k < n; ++k) {
    const double r = s.r[k];
    double phi_r = 0.0, phi_t = 0.0, rn1 = 1.0;  // r^(h-1)
    for (int h = 1; h < g.harmonics; ++h, rn1 *= r) {
      phi_r += h * rn1 * a[h] * g.y(k, h);
      phi_t += rn1 * r * a[h] * g.dy(k, h);
    }
    const double dr = phi_r - phi_t * r1[k] / (r * r);
    const double kappa = g.curvature(r, r1[k], r2[k], g.sin_theta[k], g.cos_theta[k]);
    out.r[k] = dr;
    out.phi[k] = -0.5 * (phi_r * phi_r + phi_t * phi_t / (r * r)) - kappa + phi_r * dr;
  }
  return out;
}

void check(int dimension, double aspect_ratio, const InviscidDropResolution& res) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument(
        fmt::format("inviscid drop: dimension {}, expected 2 or 3", dimension));
  }
  if (!(aspect_ratio <= kInviscidDropMaxAspectRatio &&
        aspect_ratio >= 1.0 / kInviscidDropMaxAspectRatio)) {
    throw std::invalid_argument(fmt::format(
        "inviscid drop: aspect ratio {}, expected within 1/{} .. {} (more modes needed beyond)",
        aspect_ratio, kInviscidDropMaxAspectRatio, kInviscidDropMaxAspectRatio));
  }
  if (res.nodes < 8 || res.harmonics < 2 || res.harmonics > res.nodes || !(res.step > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "inviscid drop: {} nodes, {} harmonics, step {}: expected >= 8 nodes, 2 .. nodes "
        "harmonics and a positive step",
        res.nodes, res.harmonics, res.step));
  }
}

}  // namespace

InviscidDropRecord simulate_inviscid_drop(int dimension, double aspect_ratio, double end_time,
                                          double sample_every, const InviscidDropResolution& res) {
  check(dimension, aspect_ratio, res);
  if (!(end_time > 0.0) || !(sample_every > 0.0) || !std::isfinite(end_time)) {
    throw std::invalid_argument(
        fmt::format("inviscid drop: end time {} and sample interval {}, expected both > 0",
                    end_time, sample_every));
  }
  const Grid g(dimension, res);
  const int nodes = res.nodes;
  // Semi-axes a (along x) and b of the disc's or ball's volume.
  const double a = dimension == 2 ? std::sqrt(aspect_ratio) : std::pow(aspect_ratio, 2.0 / 3.0);
  const double b = a / aspect_ratio;
  State s{VectorXd(nodes), VectorXd::Zero(nodes)};
  for (int k = 0; k < nodes; ++k) {
    s.r[k] = a * b / std::hypot(b * g.cos_theta[k], a * g.sin_theta[k]);
  }
  const int per_sample = std::max(1, static_cast<int>(std::ceil(sample_every / res.step)));
  const double dt = sample_every / per_sample;
  const double v0 = g.volume(s.r);
  MatrixXd basis(nodes, res.harmonics);
  InviscidDropRecord rec;
  double e0 = 0.0;
  const double e_round = dimension == 2 ? 2.0 * kPi : 4.0 * kPi;  // the circle's or sphere's
  const auto advance = [&](const State& x, const State& k, double h) {
    return State{x.r + h * k.r, x.phi + h * k.phi};
  };
  for (long sample = 0;; ++sample) {
    const double t = sample * sample_every;
    rec.time.push_back(t);
    rec.mode2.push_back(g.mode2(s.r));
    rec.volume_drift = std::max(rec.volume_drift, std::abs(g.volume(s.r) / v0 - 1.0));
    // The step's first stage gives the energy's dR/dt too.
    State k1 = rates(g, s, basis);
    const double e = g.energy(s.r, s.phi, k1.r);
    if (sample == 0) e0 = e;
    rec.energy_drift = std::max(rec.energy_drift, std::abs(e - e0) / (e0 - e_round));
    if (t + 0.5 * sample_every > end_time) break;
    for (int step = 0; step < per_sample; ++step) {
      if (step > 0) k1 = rates(g, s, basis);
      const State k2 = rates(g, advance(s, k1, 0.5 * dt), basis);
      const State k3 = rates(g, advance(s, k2, 0.5 * dt), basis);
      const State k4 = rates(g, advance(s, k3, dt), basis);
      s.r = g.filter * (s.r + dt / 6.0 * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r));
      s.phi = g.filter * (s.phi + dt / 6.0 * (k1.phi + 2.0 * k2.phi + 2.0 * k3.phi + k4.phi));
    }
  }
  return rec;
}

double inviscid_drop_frequency_ratio(int dimension, double aspect_ratio, double from, double to,
                                     const InviscidDropResolution& res) {
  check(dimension, aspect_ratio, res);
  const double rayleigh = rayleigh_frequency(dimension, 2, 1.0, 1.0, 1.0);  // the units' omega
  if (!(from >= 0.0) || !(to > from)) {
    throw std::invalid_argument(
        fmt::format("inviscid drop: window {} .. {}, expected 0 <= from < to", from, to));
  }
  const InviscidDropRecord rec =
      simulate_inviscid_drop(dimension, aspect_ratio, to, 2.0 * kPi / rayleigh / 100.0, res);
  std::vector<double> t, s;
  for (std::size_t i = 0; i < rec.time.size(); ++i) {
    if (rec.time[i] < from - 1e-12 || rec.time[i] > to + 1e-12) continue;
    t.push_back(rec.time[i]);
    s.push_back(rec.mode2[i]);
  }
  return fit_damped_cosine(t, s).omega / rayleigh;
}

}  // namespace meniscus
