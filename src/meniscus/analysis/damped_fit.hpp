#pragma once
// Least-squares fit of a damped cosine
//   s(t) = A exp(-gamma t) cos(omega t + phi) + C
// to samples (t_k, s_k), for the frequency and damping of an oscillating drop.
//
// Initial guess: omega scanned over a grid (gamma = 0, a cos + b sin + C solved linearly at each
// omega), gamma from the amplitudes of the two halves of the record; then Levenberg-Marquardt on
// all five parameters. Uncertainties are 1 sigma from the covariance sigma^2 (J^T J)^-1 with
// sigma^2 = RSS / (n - 5), which assumes independent residuals of equal variance.
#include <cstddef>
#include <span>

namespace meniscus {

struct DampedFit {
  double omega = 0.0;      // rad/s, > 0
  double gamma = 0.0;      // 1/s (negative: a growing oscillation)
  double amplitude = 0.0;  // A > 0, at t = 0 (the model's time origin, not the first sample)
  double phase = 0.0;      // phi in (-pi, pi]
  double offset = 0.0;     // C
  double omega_sigma = 0.0, gamma_sigma = 0.0, amplitude_sigma = 0.0, phase_sigma = 0.0,
         offset_sigma = 0.0;
  double rms_relative = 0.0;  // RMS residual / the amplitude at the first sample
  std::size_t samples = 0;
  double periods = 0.0;  // periods covered: omega (t_last - t_first) / (2 pi)
  int iterations = 0;    // Levenberg-Marquardt iterations
  bool converged = false;
};

inline constexpr std::size_t kDampedFitMinSamples = 20;
inline constexpr double kDampedFitMinPeriods = 0.75;

// The fit. Throws std::invalid_argument with the reason when it cannot be done: t and s of
// different lengths, fewer than kDampedFitMinSamples samples, a non-finite sample, times not
// strictly increasing, a constant signal, or a result that is no oscillation (under
// kDampedFitMinPeriods periods in the record, above the sampling's Nyquist rate, or an amplitude
// not significant against its uncertainty). A fit that stopped before converging is returned
// with converged = false.
DampedFit fit_damped_cosine(std::span<const double> t, std::span<const double> s);

}  // namespace meniscus
