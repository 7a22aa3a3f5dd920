// Disc sample sets for the 2D detection and curvature tests (paper Figs 5-6).
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "meniscus/surface/arc_coverage.hpp"
#include "meniscus/surface/sample_layouts.hpp"

namespace meniscus {

namespace {

void add_particle(SampleSet<2>& s, const Vec<2>& x, Truth truth) {
  const double d = s.spacing;
  s.store.add(x, Vec<2>::Zero(), d * d, 1.0, 0);  // m = rho0 d^2, rho0 = 1
  s.truth.push_back(truth);
}

// Concentric rings: the outer one holds exactly n points at spacing d = 2 pi / n.
SampleSet<2> shell(std::size_t n) {
  SampleSet<2> s;
  const double d = kTwoPi / static_cast<double>(n);
  s.spacing = d;
  for (std::size_t j = 0; j < n; ++j) {
    add_particle(s, direction_of(static_cast<double>(j) * d), Truth::kSurface);
  }
  // Inner rings at 1 - k d, each quasi-uniform; successive rings turned by half their spacing so
  // that no radial line of particles forms. Below d/2 a ring would be too small: a centre
  // particle takes its place.
  for (int k = 1;; ++k) {
    const double radius = 1.0 - k * d;
    if (radius < 0.5 * d) {
      add_particle(s, Vec<2>::Zero(), Truth::kInterior);
      break;
    }
    const long count = std::lround(kTwoPi * radius / d);
    const double step = kTwoPi / static_cast<double>(count);
    const double phase = (k % 2) * 0.5 * step;
    for (long j = 0; j < count; ++j) {
      add_particle(s, radius * direction_of(phase + static_cast<double>(j) * step),
                   Truth::kInterior);
    }
  }
  return s;
}

// Particles with 1 - |x| < d/2 on the lattice (k + 1/2) d clipped to the unit disc.
std::size_t rim_count(double d) {
  const long m = static_cast<long>(std::ceil(1.0 / d)) + 1;
  std::size_t count = 0;
  for (long a = -m; a < m; ++a) {
    for (long b = -m; b < m; ++b) {
      const double r = Vec<2>((a + 0.5) * d, (b + 0.5) * d).norm();
      if (r < 1.0 && 1.0 - r < 0.5 * d) ++count;
    }
  }
  return count;
}

SampleSet<2> lattice(std::size_t n) {
  // The rim band has area ~ pi d, so ~ pi / d particles. The count is a ragged staircase in d
  // (not monotone), so bisection stops at whichever step it meets; instead scan d finely
  // around pi / n and keep the first d whose count is nearest n.
  const double target = static_cast<double>(n);
  const double guess = 0.5 * kTwoPi / target;
  constexpr int kSteps = 400;
  double d = guess;
  double best = -1.0;
  for (int k = 0; k <= kSteps; ++k) {
    const double trial = guess * (0.8 + 0.4 * k / kSteps);
    const double miss = std::abs(static_cast<double>(rim_count(trial)) - target);
    if (best < 0.0 || miss < best) {
      best = miss;
      d = trial;
    }
  }
  SampleSet<2> s;
  s.spacing = d;
  const long m = static_cast<long>(std::ceil(1.0 / d)) + 1;
  for (long b = -m; b < m; ++b) {
    for (long a = -m; a < m; ++a) {
      const Vec<2> x((a + 0.5) * d, (b + 0.5) * d);
      const double depth = 1.0 - x.norm();
      if (depth <= 0.0) continue;
      const Truth t = depth < 0.5 * d ? Truth::kSurface
                      : depth > d     ? Truth::kInterior
                                      : Truth::kEither;
      add_particle(s, x, t);
    }
  }
  return s;
}

}  // namespace

template <>
SampleSet<2> sample_ball<2>(Layout layout, std::size_t surface_particles) {
  if (surface_particles < 8)
    throw std::invalid_argument("sample_ball: at least 8 surface particles");
  return layout == Layout::kShell ? shell(surface_particles) : lattice(surface_particles);
}

}  // namespace meniscus
