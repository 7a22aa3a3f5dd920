// 3D free surface (Zhang 2010, section 2.2): Haque-Dilts sphere coverage and the MLS interface
// fit, against geometric truth. Suites Surface3DCoverage / Surface3DFit / Surface3DCurvature /
// Surface3DThreads are fast; Surface3DFull runs the paper's full counts (Fig 8) and is long.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/surface/free_surface.hpp"
#include "meniscus/surface/interface_fit_3d.hpp"
#include "meniscus/surface/sample_layouts.hpp"
#include "meniscus/surface/sphere_coverage.hpp"

namespace meniscus {
namespace {

using V3 = Vec<3>;

// Recommended detection radius r / h (measured below: exact on lattices and shells for
// 0.87 <= r/h <= 2, no misclassification up to 20 % jitter for 1.0 <= r/h <= 1.2).
constexpr double kRadius = 1.1;

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }
double angle_deg(const V3& a, const V3& b) {
  return degrees(std::atan2(a.cross(b).norm(), a.dot(b)));
}

// nx x ny x nz lattice of spacing dx, each coordinate jittered uniformly in +-jitter dx.
ParticleStore<3> lattice_block(int nx, int ny, int nz, double dx, double jitter = 0.0,
                               unsigned seed = 1) {
  ParticleStore<3> s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        V3 x = V3(i, j, k) * dx;
        if (jitter > 0.0) x += jitter * dx * V3(u(rng), u(rng), u(rng));
        s.add(x, V3::Zero(), dx * dx * dx, 1.0, 0);
      }
  return s;
}
Eigen::Vector3i block_index(std::size_t p, int ny, int nz) {
  const int q = static_cast<int>(p);
  return {q / (ny * nz), (q / nz) % ny, q % nz};
}

// Neighbour radius: max(2r, reconstruction) with 4 % headroom, as a caller would build it.
double list_radius(double r_over_h, double h, Reconstruction rec) {
  return std::max(2.0 * r_over_h * h, reconstruction_radius(rec, h)) * 1.04;
}

struct Timing {
  double detect_us = 0.0;       // per particle
  double reconstruct_us = 0.0;  // per surface particle
};

Timing detect(ParticleStore<3>& s, double h, double r_over_h,
              Reconstruction rec = Reconstruction::kPaper, bool reconstruct = false,
              std::vector<FitStatus>* status = nullptr) {
  CellList<3> cells;
  cells.build(s.position, s.owned, list_radius(r_over_h, h, rec));
  FreeSurface<3> fs({r_over_h, rec, h});
  Timing t;
  const auto t0 = std::chrono::steady_clock::now();
  fs.detect(s, cells);
  const auto t1 = std::chrono::steady_clock::now();
  t.detect_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / s.owned;
  if (reconstruct) {
    fs.reconstruct(s, cells);
    const auto t2 = std::chrono::steady_clock::now();
    std::size_t surface = 0;
    for (std::size_t i = 0; i < s.owned; ++i) surface += s.surface[i];
    t.reconstruct_us = std::chrono::duration<double, std::micro>(t2 - t1).count() /
                       static_cast<double>(std::max<std::size_t>(surface, 1));
    if (status) *status = fs.fit_status();
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Detection

TEST(Surface3DCoverage, NoNeighbourPairAndFilamentAreSurface) {
  const double h = 1.0;
  ParticleStore<3> one;
  one.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  detect(one, h, kRadius);
  EXPECT_EQ(one.surface[0], 1);
  EXPECT_EQ(one.normal[0], V3::Zero());  // no direction without a neighbour

  ParticleStore<3> pair;
  pair.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  pair.add(V3(0.3, 0.9, -0.2), V3::Zero(), 1.0, 1.0, 0);
  detect(pair, h, kRadius);
  const V3 u = pair.position[1].normalized();
  EXPECT_EQ(pair.surface[0], 1);
  EXPECT_EQ(pair.surface[1], 1);
  EXPECT_LT(angle_deg(pair.normal[0], -u), 1e-9);  // away from the other particle
  EXPECT_LT(angle_deg(pair.normal[1], u), 1e-9);

  // A coincident pair is no cover either.
  ParticleStore<3> twin;
  twin.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  twin.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  detect(twin, h, kRadius);
  EXPECT_EQ(twin.surface[0] + twin.surface[1], 2);

  for (double r : {0.9, 1.1, 2.0}) {
    ParticleStore<3> line = lattice_block(20, 1, 1, 1.0);
    detect(line, h, r);
    for (std::size_t i = 0; i < line.size(); ++i) EXPECT_EQ(line.surface[i], 1) << "r " << r;
    EXPECT_LT(angle_deg(line.normal[0], V3(-1, 0, 0)), 1e-9);  // the filament's end
  }
  // Two particles in a row sharing one neighbour position, i.e. duplicated caps.
  ParticleStore<3> dup;
  dup.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  dup.add(V3(1, 0, 0), V3::Zero(), 1.0, 1.0, 0);
  dup.add(V3(1, 0, 0), V3::Zero(), 1.0, 1.0, 0);
  detect(dup, h, kRadius);
  EXPECT_EQ(dup.surface[0], 1);
  EXPECT_LT(angle_deg(dup.normal[0], V3(-1, 0, 0)), 1e-9);
}

// Exactly the outer layer of a lattice block for r/h in [0.87, 2]; below sqrt(3)/2 the cube
// centres of the lattice (distance sqrt(3)/2 dx from 8 particles) open gaps inside.
TEST(Surface3DCoverage, LatticeBlockExactlyOuterLayer) {
  const int n = 8;
  for (double r : {0.87, 0.9, 1.0, kRadius, 1.2, 1.5, 2.0}) {
    for (double dx : {1.0, 2.5e-4}) {
      ParticleStore<3> s = lattice_block(n, n, n, dx);
      detect(s, dx, r);
      int wrong = 0;
      for (std::size_t p = 0; p < s.size(); ++p) {
        const Eigen::Vector3i k = block_index(p, n, n);
        const bool outer = k.minCoeff() == 0 || k.maxCoeff() == n - 1;
        wrong += outer != (s.surface[p] != 0);
        if (outer && (k.array() > 0).all() && (k.array() < n - 1).head<2>().all() &&
            k.z() == n - 1) {
          EXPECT_LT(angle_deg(s.normal[p], V3(0, 0, 1)), 1e-6);  // a top-face particle
        }
      }
      EXPECT_EQ(wrong, 0) << "r/h " << r << " dx " << dx;
      // The corner's outward direction is the diagonal, by symmetry.
      EXPECT_LT(angle_deg(s.normal[0], V3(-1, -1, -1)), 1e-6);
    }
  }
  ParticleStore<3> s = lattice_block(n, n, n, 1.0);
  detect(s, 1.0, 0.85);
  EXPECT_EQ(s.surface[(3 * n + 3) * n + 3], 1) << "below sqrt(3)/2 the interior opens";
}

TEST(Surface3DCoverage, ExposureIsOneOnAFlatFaceAndOpensFromZero) {
  // store.exposure: the boundary length of the uncovered set over that of a particle on a flat
  // face of the cubic lattice: exactly 1 on a block's faces, more on edges and corners, 0 inside.
  const int n = 8;
  for (double r : {0.9, 1.0, kRadius, 1.5, 2.0}) {
    ParticleStore<3> s = lattice_block(n, n, n, 1.0);
    detect(s, 1.0, r);
    const auto at = [&](int i, int j, int k) { return static_cast<std::size_t>((i * n + j) * n + k); };
    EXPECT_NEAR(s.exposure[at(3, 4, n - 1)], 1.0, 1e-9) << r;  // top face
    EXPECT_NEAR(s.exposure[at(0, 3, 4)], 1.0, 1e-9) << r;      // a side face
    EXPECT_GT(s.exposure[at(0, 3, n - 1)], 1.0) << r;          // an edge
    EXPECT_EQ(s.exposure[at(3, 3, 3)], 0.0) << r;              // inside
  }
  // A particle P on a block's top face under a layer complete but for the particle above P, the
  // layer's four particles next to that hole moved radially outward by e dx. At r = h = dx their
  // caps touch at P's pole when e = 0; moved, they open a small uncovered patch whose boundary
  // grows in proportion to e.
  std::printf("3D particle under an opening gap: exposure / e\n");
  double previous = 0.0, slope = 0.0;
  for (const double e : {0.0, 1e-3, 2e-3, 4e-3, 1.6e-2}) {
    ParticleStore<3> s = lattice_block(n, n, n, 1.0);
    const V3 hole(3, 3, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const V3 x(i, j, n);
        if (x == hole) continue;
        const V3 d = x - hole;
        s.add(d.norm() == 1.0 ? V3(x + e * d) : x, V3::Zero(), 1.0, 1.0, 0);
      }
    }
    const std::size_t p = (3 * n + 3) * n + n - 1;
    detect(s, 1.0, 1.0);
    if (e == 0.0) {
      EXPECT_EQ(s.surface[p], 0) << "touching caps cover";
      continue;
    }
    ASSERT_EQ(s.surface[p], 1) << e;
    std::printf("  e = %.4f: exposure %.6f, / e = %.4f\n", e, s.exposure[p], s.exposure[p] / e);
    EXPECT_GT(s.exposure[p], previous);
    EXPECT_LT(s.exposure[p], 0.2) << "far below the outer layer's 1";
    if (e == 1e-3) slope = s.exposure[p] / e;
    if (e <= 4e-3) {
      EXPECT_NEAR(s.exposure[p] / e, slope, 0.05 * slope) << "linear in e";
    }
    previous = s.exposure[p];
  }
}

struct TruthCount {
  int missed = 0, false_positive = 0, either_flagged = 0, surface = 0, interior = 0;
  double max_angle = 0.0;  // outward direction against the radial one, surface particles
};
TruthCount against_truth(const SampleSet<3>& set) {
  TruthCount c;
  for (std::size_t p = 0; p < set.store.owned; ++p) {
    const bool f = set.store.surface[p] != 0;
    switch (set.truth[p]) {
      case Truth::kSurface:
        ++c.surface;
        c.missed += !f;
        if (f)
          c.max_angle =
              std::max(c.max_angle, angle_deg(set.store.normal[p], set.store.position[p]));
        break;
      case Truth::kInterior:
        ++c.interior;
        c.false_positive += f;
        break;
      case Truth::kEither:
        c.either_flagged += f;
        break;
    }
  }
  return c;
}

TEST(Surface3DCoverage, LatticeBallOuterLayer) {
  const SampleSet<3> base = sample_ball<3>(Layout::kLattice, 1220);
  for (double r : {0.9, 1.0, kRadius, 1.2, 1.5, 2.0}) {
    SampleSet<3> set = base;
    const Timing t = detect(set.store, set.spacing, r);
    const TruthCount c = against_truth(set);
    std::printf(
        "lattice ball (%zu particles, %d surface) r/h %.2f: missed %d, interior flagged %d, "
        "band flagged %d, outward vs radial max %.1f deg, %.1f us/particle\n",
        set.store.size(), c.surface, r, c.missed, c.false_positive, c.either_flagged, c.max_angle,
        t.detect_us);
    EXPECT_EQ(c.missed, 0) << r;
    EXPECT_EQ(c.false_positive, 0) << r;
    EXPECT_LT(c.max_angle, 45.0) << r;  // a staircase: the direction is only rough
  }
}

TEST(Surface3DCoverage, ShellBallExactlyOuterShell) {
  const SampleSet<3> base = sample_ball<3>(Layout::kShell, 1220);
  for (double r : {0.9, 1.0, kRadius, 1.2, 1.5, 2.0}) {
    SampleSet<3> set = base;
    const Timing t = detect(set.store, set.spacing, r);
    const TruthCount c = against_truth(set);
    std::printf(
        "shell ball (%zu particles) r/h %.2f: missed %d, interior flagged %d, outward vs "
        "radial max %.2f deg, %.1f us/particle\n",
        set.store.size(), r, c.missed, c.false_positive, c.max_angle, t.detect_us);
    EXPECT_EQ(c.missed, 0) << r;
    EXPECT_EQ(c.false_positive, 0) << r;
    EXPECT_LT(c.max_angle, 10.0) << r;
  }
}

// A cubic void of w^3 missing particles in the middle of a block. Particles sharing a face with
// a void cell must be flagged, particles two or more cells from it (and off the outer faces)
// must not; those touching it by an edge or corner may go either way. A void is a concave free
// surface: once r approaches its size, the particles across it cover the rim, so narrow voids
// are seen only at small r (printed).
TEST(Surface3DCoverage, InternalVoidRimFlagged) {
  for (const int w : {3, 5}) {
    const int n = w + 8, lo = 4, hi = 4 + w - 1;
    auto in_void = [&](const Eigen::Vector3i& k) {
      return (k.array() >= lo).all() && (k.array() <= hi).all();
    };
    for (double r : {0.9, 1.0, kRadius, 1.2, 1.3, 1.5, 2.0}) {
      ParticleStore<3> full = lattice_block(n, n, n, 1.0);
      ParticleStore<3> s;
      std::vector<Eigen::Vector3i> index;
      for (std::size_t p = 0; p < full.size(); ++p) {
        const Eigen::Vector3i k = block_index(p, n, n);
        if (in_void(k)) continue;
        s.add(full.position[p], V3::Zero(), 1.0, 1.0, 0);
        index.push_back(k);
      }
      detect(s, 1.0, r);
      int rim_missed = 0, far_flagged = 0, rim = 0;
      double worst_angle = 0.0;
      for (std::size_t p = 0; p < s.size(); ++p) {
        const Eigen::Vector3i k = index[p];
        const bool outer = k.minCoeff() == 0 || k.maxCoeff() == n - 1;
        // Distance in cells to the void box, per axis.
        const Eigen::Vector3i gap = (Eigen::Vector3i::Constant(lo) - k)
                                        .cwiseMax(k - Eigen::Vector3i::Constant(hi))
                                        .cwiseMax(0);
        if (gap.sum() == 1) {
          ++rim;
          rim_missed += !s.surface[p];
          const Eigen::Vector3i into = k.cwiseMax(lo).cwiseMin(hi) - k;
          if (s.surface[p])
            worst_angle = std::max(worst_angle, angle_deg(s.normal[p], into.cast<double>()));
        }
        if (!outer && gap.maxCoeff() >= 2) far_flagged += s.surface[p];
      }
      std::printf(
          "void %d^3, r/h %.2f: rim flagged %d of %d (direction within %.1f deg of the "
          "face normal), far particles flagged %d\n",
          w, r, rim - rim_missed, rim, worst_angle, far_flagged);
      EXPECT_EQ(rim, 6 * w * w);
      EXPECT_EQ(far_flagged, 0) << "r/h " << r;
      EXPECT_LT(worst_angle, 60.0);
      if (r <= 1.5) {
        EXPECT_EQ(rim_missed, 0) << "void " << w << " r/h " << r;
      }
    }
  }
}

// Misclassification on jittered blocks (each coordinate uniform in +-j dx, two seeds, 12^3):
// missed = outer-layer particles not flagged, false = inner particles flagged.
TEST(Surface3DCoverage, JitteredBlockMisclassification) {
  const int n = 12;
  const std::vector<double> radii = {0.9, 1.0, kRadius, 1.2, 1.3, 1.5, 2.0};
  std::printf("jitter  r/h:");
  for (double r : radii) std::printf("   %4.2f (miss/false %%)", r);
  std::printf("\n");
  for (double jitter : {0.05, 0.10, 0.20, 0.30}) {
    std::printf("%5.0f %%     ", 100.0 * jitter);
    for (double r : radii) {
      int missed = 0, false_pos = 0, outer_n = 0, inner_n = 0;
      for (unsigned seed : {11u, 12u}) {
        ParticleStore<3> s = lattice_block(n, n, n, 1.0, jitter, seed);
        detect(s, 1.0, r);
        for (std::size_t p = 0; p < s.size(); ++p) {
          const Eigen::Vector3i k = block_index(p, n, n);
          const bool outer = k.minCoeff() == 0 || k.maxCoeff() == n - 1;
          (outer ? outer_n : inner_n) += 1;
          if (outer)
            missed += !s.surface[p];
          else
            false_pos += s.surface[p];
        }
      }
      const double miss_pct = 100.0 * missed / outer_n, false_pct = 100.0 * false_pos / inner_n;
      std::printf("   %6.2f / %6.2f       ", miss_pct, false_pct);
      if (r == kRadius && jitter <= 0.2) {
        EXPECT_EQ(missed + false_pos, 0) << "jitter " << jitter;
      }
    }
    std::printf("\n");
  }
}

// The certificate pre-filter only ever skips the exact test where it would say "covered", and
// within the exact test only the rims it would find covered: flags, directions and rim lengths
// are identical with and without it.
TEST(Surface3DCoverage, PrefilterNeverChangesAResult) {
  struct Layout3 {
    ParticleStore<3> s;
    double h;
  };
  std::vector<Layout3> layouts;
  layouts.push_back({lattice_block(8, 8, 8, 1.0), 1.0});
  for (unsigned k = 0; k < 4; ++k)
    layouts.push_back({lattice_block(8, 8, 8, 1.0, 0.1 * (k + 1), 20 + k), 1.0});
  {
    auto set = sample_ball<3>(Layout::kShell, 500);
    layouts.push_back({set.store, set.spacing});
    auto lat = sample_ball<3>(Layout::kLattice, 300);
    layouts.push_back({lat.store, lat.spacing});
  }
  // As the detection uses it (the nearest caps tried first), and with all caps at once.
  const CoverageCertificate cert = CoverageCertificate::geodesic(4);
  CoverageCertificate all_caps = cert;
  all_caps.near_fraction = 0.0;
  CoverageCertificate wide_near = cert;  // the detection's reach at r = dx
  wide_near.near_fraction = 0.8;
  std::size_t certified = 0, interior = 0, total = 0, surface_rims = 0, rims_held = 0;
  for (double r : {0.87, kRadius, 1.4, 2.0}) {
    for (const Layout3& l : layouts) {
      CellList<3> cells;
      cells.build(l.s.position, l.s.owned, 2.0 * r * l.h * 1.04);
      SphereCoverageScratch scratch;
      std::size_t longest = 0;
      for (std::size_t i = 0; i < l.s.owned; ++i)
        longest = std::max(longest, cells.neighbours(i).size());
      scratch.reserve(longest);
      for (std::size_t i = 0; i < l.s.owned; ++i) {
        const CoverageResult a =
            sphere_coverage(l.s.position[i], cells.neighbours(i), l.s.position, r * l.h, scratch);
        const CoverageResult b = sphere_coverage(l.s.position[i], cells.neighbours(i), l.s.position,
                                                 r * l.h, scratch, &cert);
        const CoverageResult c = sphere_coverage(l.s.position[i], cells.neighbours(i), l.s.position,
                                                 r * l.h, scratch, &all_caps);
        ASSERT_EQ(a.uncovered, b.uncovered) << "r " << r << " particle " << i;
        ASSERT_EQ(a.outward, b.outward);
        ASSERT_EQ(a.rim_length, b.rim_length);
        ASSERT_EQ(a.uncovered, c.uncovered) << "r " << r << " particle " << i;
        ASSERT_EQ(a.outward, c.outward);
        ASSERT_EQ(a.rim_length, c.rim_length);
        // A particle expected on the surface skips the proof of coverage, not the rim samples.
        for (const CoverageCertificate* k :
             {&cert, static_cast<const CoverageCertificate*>(&wide_near)}) {
          for (const bool expect_uncovered : {false, true}) {
            const CoverageResult d =
                sphere_coverage(l.s.position[i], cells.neighbours(i), l.s.position, r * l.h,
                                scratch, k, expect_uncovered);
            ASSERT_EQ(a.uncovered, d.uncovered) << "r " << r << " particle " << i;
            ASSERT_EQ(a.outward, d.outward);
            ASSERT_EQ(a.rim_length, d.rim_length);
            if (expect_uncovered) {
              EXPECT_FALSE(d.certified);
            }
          }
        }
        certified += b.certified;
        interior += !a.uncovered;
        ++total;
        if (a.uncovered) {
          surface_rims += b.caps;
          rims_held += b.rims_held;
        }
      }
    }
  }
  std::printf(
      "certificate (162 directions, delta %.2f deg): %zu of %zu interior particles proved "
      "covered without the exact test (%zu tested)\n",
      degrees(cert.delta), certified, interior, total);
  std::printf("rim certificate: %zu of the surface particles' %zu rims proved covered\n", rims_held,
              surface_rims);
  EXPECT_GT(certified, interior / 2);
  EXPECT_GT(rims_held, surface_rims / 3);
  // The scratch holds the directions of frequency 6 at most.
  EXPECT_EQ(CoverageCertificate::geodesic(6).directions.size(), kMaxCertificateDirections);
  EXPECT_THROW(CoverageCertificate::geodesic(7), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The MLS fit

std::vector<V3> scattered(std::size_t n, unsigned seed, double (*height)(double, double)) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<V3> pts = {V3(0.0, 0.0, height(0.0, 0.0))};
  while (pts.size() < n) {
    const double x = u(rng), y = u(rng);
    if (x * x + y * y < 0.95) pts.emplace_back(x, y, height(x, y));
  }
  return pts;
}

TEST(Surface3DFit, ReproducesPolynomialsOfItsBasis) {
  // f = 0.1 + 0.2x - 0.3y + 0.5x^2 - 0.7xy + 0.4y^2 + cubic + quartic parts.
  static auto quadratic = [](double x, double y) {
    return 0.1 + 0.2 * x - 0.3 * y + 0.5 * x * x - 0.7 * x * y + 0.4 * y * y;
  };
  static auto cubic = [](double x, double y) {
    return quadratic(x, y) + 0.3 * x * x * x - 0.2 * x * x * y + 0.6 * y * y * y;
  };
  static auto quartic = [](double x, double y) {
    return cubic(x, y) + 0.25 * x * x * x * x - 0.5 * x * x * y * y + 0.15 * x * y * y * y;
  };
  struct Case {
    MlsBasis basis;
    double (*height)(double, double);
  };
  for (const Case c :
       {Case{MlsBasis::kQuadratic, +[](double x, double y) { return quadratic(x, y); }},
        Case{MlsBasis::kCubic, +[](double x, double y) { return cubic(x, y); }},
        Case{MlsBasis::kQuartic, +[](double x, double y) { return quartic(x, y); }}}) {
    const std::vector<V3> pts = scattered(60, 5, c.height);
    for (MlsDerivatives kind : {MlsDerivatives::kFull, MlsDerivatives::kDiffuse}) {
      const MlsFit f = mls_height_fit(pts, c.basis, kind, 1e-6);
      ASSERT_TRUE(f.ok);
      EXPECT_NEAR(f.d.f, 0.1, 1e-11);
      EXPECT_NEAR(f.d.fx, 0.2, 1e-11);
      EXPECT_NEAR(f.d.fy, -0.3, 1e-11);
      EXPECT_NEAR(f.d.fxx, 1.0, 1e-10);
      EXPECT_NEAR(f.d.fxy, -0.7, 1e-10);
      EXPECT_NEAR(f.d.fyy, 0.8, 1e-10);
    }
  }
}

// The full derivatives are the derivatives of the MLS approximant z^h(x) (Eq 42): compared with
// central differences of z^h, obtained by moving the evaluation point (shifting the points).
TEST(Surface3DFit, FullDerivativesAreThoseOfTheApproximant) {
  static auto sphere = [](double x, double y) {
    return std::sqrt(4.0 - x * x - y * y) - 2.0 + 0.3 * x;
  };
  const std::vector<V3> pts = scattered(
      40, 9, +[](double x, double y) { return sphere(x, y); });
  for (MlsBasis basis : {MlsBasis::kQuadratic, MlsBasis::kQuartic}) {
    auto value_at = [&](double ex, double ey) {
      std::vector<V3> shifted = pts;
      for (V3& p : shifted) p -= V3(ex, ey, 0.0);
      return mls_height_fit(shifted, basis, MlsDerivatives::kFull, 1e-8).d.f;
    };
    const MlsFit full = mls_height_fit(pts, basis, MlsDerivatives::kFull, 1e-8);
    const MlsFit diffuse = mls_height_fit(pts, basis, MlsDerivatives::kDiffuse, 1e-8);
    ASSERT_TRUE(full.ok && diffuse.ok);
    const double e = 1e-4, f0 = value_at(0, 0);
    const double fx = (value_at(e, 0) - value_at(-e, 0)) / (2 * e);
    const double fy = (value_at(0, e) - value_at(0, -e)) / (2 * e);
    const double fxx = (value_at(e, 0) - 2 * f0 + value_at(-e, 0)) / (e * e);
    const double fyy = (value_at(0, e) - 2 * f0 + value_at(0, -e)) / (e * e);
    const double fxy =
        (value_at(e, e) - value_at(e, -e) - value_at(-e, e) + value_at(-e, -e)) / (4 * e * e);
    EXPECT_NEAR(full.d.fx, fx, 1e-7);
    EXPECT_NEAR(full.d.fy, fy, 1e-7);
    EXPECT_NEAR(full.d.fxx, fxx, 1e-4);
    EXPECT_NEAR(full.d.fxy, fxy, 1e-4);
    EXPECT_NEAR(full.d.fyy, fyy, 1e-4);
    std::printf("basis %d: f_xx full %.6f (differences %.6f), diffuse %.6f; exact -0.5\n",
                static_cast<int>(basis), full.d.fxx, fxx, diffuse.d.fxx);
  }
}

TEST(Surface3DFit, CurvatureSignNormalAndUnits) {
  // z = -x^2 / 2R - y^2 / 2R (a drop seen from outside) and the bowl z = +...: kappa = +-2/R.
  const double r = 3.0;
  const HeightDerivatives drop{0.0, 0.0, 0.0, -1.0 / r, 0.0, -1.0 / r};
  const HeightDerivatives bowl{0.0, 0.0, 0.0, 1.0 / r, 0.0, 1.0 / r};
  EXPECT_NEAR(height_total_curvature(drop), 2.0 / r, 1e-15);
  EXPECT_NEAR(height_total_curvature(bowl), -2.0 / r, 1e-15);
  const HeightDerivatives tilted{0.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_LT(angle_deg(height_normal(tilted), V3(-1, 0, 1)), 1e-12);  // Eq 50
}

TEST(Surface3DFit, LocalFrameIsOrthonormalNearTheWorldYAxis) {
  // Eq 25 as printed divides by |y x z'|, which vanishes as z' -> y.
  for (const V3& z :
       {V3(0, 1, 0), V3(1e-17, 1, -1e-17), V3(1e-9, -1, 0), V3(0, 0, 1), V3(1, 1, 1)}) {
    const LocalFrame f = local_frame(z, V3::Zero(), V3::Zero(), 1.0);
    ASSERT_TRUE(f.valid);
    EXPECT_TRUE(f.axes.allFinite());
    EXPECT_LT((f.axes * f.axes.transpose() - Mat<3>::Identity()).norm(), 1e-15);
    EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-15);
    EXPECT_LT(angle_deg(f.axes.row(2).transpose(), z), 1e-12);
  }
}

// Flat faces: zero curvature and the face normal, for both reconstructions, on the +z face and on
// the +y face (z' parallel to the world y axis: the near-parallel case of Eq 25).
TEST(Surface3DFit, FlatFacesHaveZeroCurvature) {
  const int nx = 14, ny = 14, nz = 14;
  for (Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
    ParticleStore<3> s = lattice_block(nx, ny, nz, 2.5e-4);
    std::vector<FitStatus> status;
    detect(s, 2.5e-4, kRadius, rec, true, &status);
    int checked = 0;
    for (std::size_t p = 0; p < s.size(); ++p) {
      ASSERT_TRUE(s.normal[p].allFinite() && std::isfinite(s.curvature[p]));
      const Eigen::Vector3i k = block_index(p, ny, nz);
      // Face particles farther than the MLS support (4h) from every edge.
      auto inner = [&](int a, int n) { return a >= 5 && a <= n - 6; };
      V3 face = V3::Zero();
      if (k.z() == nz - 1 && inner(k.x(), nx) && inner(k.y(), ny)) face = V3(0, 0, 1);
      if (k.y() == ny - 1 && inner(k.x(), nx) && inner(k.z(), nz)) face = V3(0, 1, 0);
      if (face == V3::Zero()) continue;
      ++checked;
      EXPECT_EQ(status[p], FitStatus::kOk);
      EXPECT_LT(std::abs(s.curvature[p]) * 2.5e-4, 1e-9);
      EXPECT_LT(angle_deg(s.normal[p], face), 1e-6);
    }
    EXPECT_EQ(checked, 2 * 4 * 4);
  }
}

// A particle exactly at the mean of its neighbours: no z' from Eq 24; the coverage direction
// takes over (reported as a fallback), or, without one, the fit fails cleanly.
TEST(Surface3DFit, ParticleAtItsNeighboursMean) {
  const double h = 1.0;
  ParticleStore<3> s;
  s.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int c : {-1, 0, 1}) {
        if (a == 0 && b == 0 && c == 0) continue;
        s.add(V3(a, b, c) * 0.7 * h, V3::Zero(), 1.0, 1.0, 0);
        s.surface.back() = c == 0 ? 1 : 0;  // the plane through the particle is the surface
      }
  s.surface[0] = 1;
  const FitParams fp = fit_params(Reconstruction::kPaper, h);
  CellList<3> cells;
  cells.build(s.position, s.owned, reconstruction_radius(Reconstruction::kPaper, h) * 1.04);
  InterfaceFitScratch scratch;
  scratch.reserve(cells.neighbours(0).size());
  std::vector<V3> det(s.size(), V3::Zero());
  det[0] = V3(0, 0, 1);
  const InterfaceFit f =
      fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
  EXPECT_EQ(f.status, FitStatus::kFallback);
  EXPECT_TRUE(f.normal.allFinite());
  EXPECT_LT(angle_deg(f.normal, V3(0, 0, 1)), 1e-9);
  EXPECT_NEAR(f.curvature, 0.0, 1e-9);

  det[0] = V3::Zero();
  const InterfaceFit g =
      fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
  EXPECT_EQ(g.status, FitStatus::kFailed);
  EXPECT_EQ(g.normal, V3::Zero());
  EXPECT_EQ(g.curvature, 0.0);
}

TEST(Surface3DFit, SurfacePlaneNormal) {
  std::vector<V3> plane;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) plane.emplace_back(a, b, 0.3 * a - 0.2 * b);
  const V3 n = surface_plane_normal(plane, V3(0, 0, 1));
  EXPECT_LT(angle_deg(n, V3(-0.3, 0.2, 1.0)), 1e-9);
  EXPECT_LT(angle_deg(surface_plane_normal(plane, V3(0, 0, -1)), V3(0.3, -0.2, -1.0)), 1e-9);
  const std::vector<V3> line = {V3(0, 0, 0), V3(1, 1, 0), V3(2, 2, 0), V3(3, 3, 0)};
  EXPECT_EQ(surface_plane_normal(line, V3(0, 0, 1)), V3::Zero());
  EXPECT_EQ(surface_plane_normal(std::vector<V3>{V3(0, 0, 0), V3(1, 0, 0)}, V3(0, 0, 1)),
            V3::Zero());
}

// A surface particle whose neighbours lie to one side (as under the flattened pole of a 3D
// collision): O' sits beside it and the paper's z' (Eq 24) is tilted 60 degrees from the
// normal. Measured: curvature 6 % off in the paper frame, 0.2 % in the frame of the surface
// neighbours' plane. (In the collision, tilts near 90 degrees gave 100/dx.)
TEST(Surface3DFit, LopsidedNeighboursTiltThePaperFrameNotTheSurfacePlane) {
  const double h = 1.0, spacing = 0.7, radius = 8.0;
  auto cap = [&](double x, double y) {
    return std::sqrt(radius * radius - x * x - y * y) - radius;
  };
  ParticleStore<3> s;
  std::vector<V3> det;
  auto add = [&](const V3& x, bool surface) {
    s.add(x, V3::Zero(), 1.0, 1.0, 0);
    s.surface.back() = surface ? 1 : 0;
    det.push_back(surface ? V3(x + V3(0, 0, radius)).normalized() : V3::Zero());
  };
  add(V3::Zero(), true);  // the particle, at the top of a sphere of radius 8h
  for (int a = -6; a <= 6; ++a)
    for (int b = -6; b <= 6; ++b) {
      const double x = spacing * a, y = spacing * b;
      if ((a != 0 || b != 0) && x * x + y * y < 3.2 * 3.2) add(V3(x, y, cap(x, y)), true);
      const double xi = x + 0.35, yi = y + 0.35;  // interior: only on the +x side, just below
      if (xi > 0.5 && xi * xi + yi * yi < 2.0 * 2.0) add(V3(xi, yi, cap(xi, yi) - 0.1), false);
    }
  CellList<3> cells;
  cells.build(s.position, s.owned, reconstruction_radius(Reconstruction::kPaper, h) * 1.04);
  InterfaceFitScratch scratch;
  scratch.reserve(cells.neighbours(0).size());
  FitParams fp = fit_params(Reconstruction::kPaper, h);
  // The paper's frame: z' from O' is far from the normal (+z) here.
  V3 origin = V3::Zero();
  int count = 0;
  for (const std::uint32_t j : cells.neighbours(0)) {
    if (s.position[j].norm() < 2.0 * h) {
      origin += s.position[j];
      ++count;
    }
  }
  origin /= count;
  EXPECT_GT(angle_deg(-origin, V3(0, 0, 1)), 55.0);
  const InterfaceFit paper =
      fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
  fp.plane_frame_below_cosine = 1.0;
  const InterfaceFit plane =
      fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
  fp.plane_frame_below_cosine = plane_frame_below_cosine("guarded");  // z' 60 degrees off: replaced
  const InterfaceFit guarded =
      fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
  EXPECT_EQ(guarded.curvature, plane.curvature);
  const double truth = 2.0 / radius;  // total curvature, positive on a convex surface
  EXPECT_EQ(plane.status, FitStatus::kOk);
  EXPECT_LT(std::abs(plane.curvature - truth), 0.01 * truth) << plane.curvature;
  EXPECT_LT(angle_deg(plane.normal, V3(0, 0, 1)), 0.5);
  // The paper frame's fit is far off.
  EXPECT_GT(std::abs(paper.curvature - truth), 10.0 * std::abs(plane.curvature - truth))
      << paper.curvature;
  std::printf(
      "lopsided stencil: z' tilted %.1f deg; curvature paper frame %.4g, surface plane %.4g, truth "
      "%.4g\n",
      angle_deg(-origin, V3(0, 0, 1)), paper.curvature, plane.curvature, truth);
}

// All surface neighbours on one line: the moment matrix of every basis is singular (or, nearly
// on a line, hopelessly conditioned). It must be refused, not inverted.
TEST(Surface3DFit, CollinearNeighboursAreRefused) {
  std::vector<V3> line = {V3::Zero()};
  for (int k = -4; k <= 4; ++k)
    if (k != 0) line.emplace_back(0.2 * k, 0.1 * k, -0.05 * k * k);
  for (MlsBasis b : {MlsBasis::kParaboloid, MlsBasis::kQuadratic, MlsBasis::kQuartic}) {
    const MlsFit f = mls_height_fit(line, b, MlsDerivatives::kFull, 1e-6);
    EXPECT_FALSE(f.ok) << static_cast<int>(b);
    EXPECT_LT(f.rcond, 1e-6);
  }
  std::vector<V3> nearly = line;
  for (std::size_t k = 1; k < nearly.size(); ++k) nearly[k].y() += 1e-7 * ((k * 7) % 3);
  EXPECT_FALSE(mls_height_fit(nearly, MlsBasis::kQuadratic, MlsDerivatives::kFull, 1e-6).ok);

  // Through FreeSurface's path: the particle on a bed of interior particles, its surface
  // neighbours on a line.
  const double h = 1.0;
  ParticleStore<3> s;
  s.add(V3::Zero(), V3::Zero(), 1.0, 1.0, 0);
  for (int k = -3; k <= 3; ++k)
    if (k != 0) {
      s.add(V3(0.6 * k, 0.0, 0.0), V3::Zero(), 1.0, 1.0, 0);
      s.surface.back() = 1;
    }
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) s.add(V3(0.7 * a, 0.7 * b, -0.7), V3::Zero(), 1.0, 1.0, 0);
  s.surface[0] = 1;
  for (Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
    const FitParams fp = fit_params(rec, h);
    CellList<3> cells;
    cells.build(s.position, s.owned, reconstruction_radius(rec, h) * 1.04);
    InterfaceFitScratch scratch;
    scratch.reserve(cells.neighbours(0).size());
    std::vector<V3> det(s.size(), V3::Zero());
    det[0] = V3(0, 0, 1);
    const InterfaceFit f =
        fit_interface_3d(0, s.position, s.surface, det, cells.neighbours(0), fp, scratch);
    EXPECT_EQ(f.status, FitStatus::kFailed);
    EXPECT_EQ(f.curvature, 0.0);
    EXPECT_EQ(f.normal, V3(0, 0, 1));  // the coverage direction
  }
}

// A stencil whose points lie on the two axes of the frame (the centre of a cube's face, where
// the neighbours sit in a symmetric cross) samples x'y' only at round-off. The quadratic fit must
// refuse it rather than return a coefficient of round-off over round-off (f_xy = 2.5e17 on the
// cube's face at 0.75 ms, which sent a particle to 1e8 m/s); the paraboloid, which has no x'y',
// fits it.
TEST(Surface3DFit, CrossStencilRefusesTheTermItDoesNotSample) {
  const double rx = 0.32, ry = 0.297;  // the two rings of the face's stencil, in support units
  std::vector<V3> cross = {V3::Zero()};
  for (const auto& [r, z] : {std::pair{rx, -0.035}, std::pair{ry, -0.02}}) {
    // Round-off off the axes, as the rotation into the frame leaves it.
    cross.emplace_back(r, 3e-16, z);
    cross.emplace_back(-2e-16, r, z);
    cross.emplace_back(-r, -6e-16, z);
    cross.emplace_back(1e-16, -r, z);
  }
  for (MlsDerivatives kind : {MlsDerivatives::kFull, MlsDerivatives::kDiffuse}) {
    EXPECT_FALSE(mls_height_fit(cross, MlsBasis::kQuadratic, kind, 1e-6).ok);
    EXPECT_FALSE(mls_height_fit(cross, MlsBasis::kQuartic, kind, 1e-6).ok);
    const MlsFit p = mls_height_fit(cross, MlsBasis::kParaboloid, kind, 1e-6);
    ASSERT_TRUE(p.ok);
    EXPECT_NEAR(p.d.fxy, 0.0, 1e-12);
    EXPECT_LT(std::abs(p.d.fxx), 10.0);
    EXPECT_NEAR(p.d.fxx, p.d.fyy, 1e-12);
  }
  // A sampled cross term is kept: one point off the axes.
  std::vector<V3> sampled = cross;
  sampled.emplace_back(0.2, 0.2, -0.03);
  sampled.emplace_back(-0.2, 0.2, -0.03);
  EXPECT_TRUE(mls_height_fit(sampled, MlsBasis::kQuadratic, MlsDerivatives::kFull, 1e-6).ok);
}

// ---------------------------------------------------------------------------------------------
// Curvature and normals on the ball layouts (paper Figs 7-8)

struct Errors {
  double max_rel = 0.0, rms_rel = 0.0;      // of H = kappa / 2 against 1 / R
  double max_angle = 0.0, rms_angle = 0.0;  // normal against the radial direction, degrees
  std::size_t scored = 0, fallback = 0, failed = 0;
  double detect_us = 0.0, reconstruct_us = 0.0;
};

// Only the particles within `layers` spacings of the surface stay owned; the rest become ghosts:
// still neighbours, but with no neighbour row of their own (the lists of a 4h radius for a
// quarter of a million particles would take gigabytes, and their flags are not scored).
SampleSet<3> outer_owned(const SampleSet<3>& in, double layers) {
  SampleSet<3> out;
  out.spacing = in.spacing;
  out.radius = in.radius;
  std::size_t owned = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t p = 0; p < in.store.size(); ++p) {
      const double depth = in.radius - in.store.position[p].norm();
      if ((depth < layers * in.spacing) != (pass == 0)) continue;
      out.store.add(in.store.position[p], V3::Zero(), in.store.mass[p], 1.0, 0);
      out.truth.push_back(in.truth[p]);
    }
    if (pass == 0) owned = out.store.size();
  }
  out.store.owned = owned;  // add() counts every particle as owned
  return out;
}

Errors curvature_errors(SampleSet<3> set, Reconstruction rec, bool require_exact_detection) {
  std::vector<FitStatus> status;
  const Timing t = detect(set.store, set.spacing, kRadius, rec, true, &status);
  Errors e;
  e.detect_us = t.detect_us;
  e.reconstruct_us = t.reconstruct_us;
  if (require_exact_detection) {
    const TruthCount c = against_truth(set);
    EXPECT_EQ(c.missed + c.false_positive, 0);
  }
  double sum_rel = 0.0, sum_angle = 0.0;
  for (std::size_t p = 0; p < set.store.owned; ++p) {
    const ParticleStore<3>& s = set.store;
    if (!s.surface[p]) {
      EXPECT_EQ(s.curvature[p], 0.0);
      EXPECT_EQ(s.normal[p], V3::Zero());
      continue;
    }
    EXPECT_TRUE(std::isfinite(s.curvature[p]) && s.normal[p].allFinite());
    e.fallback += status[p] == FitStatus::kFallback;
    e.failed += status[p] == FitStatus::kFailed;
    if (set.truth[p] != Truth::kSurface) continue;
    const double rel = std::abs(0.5 * s.curvature[p] * set.radius - 1.0);
    const double angle = angle_deg(s.normal[p], s.position[p]);
    e.max_rel = std::max(e.max_rel, rel);
    e.max_angle = std::max(e.max_angle, angle);
    sum_rel += rel * rel;
    sum_angle += angle * angle;
    ++e.scored;
  }
  e.rms_rel = std::sqrt(sum_rel / e.scored);
  e.rms_angle = std::sqrt(sum_angle / e.scored);
  return e;
}

void print_row(const char* name, std::size_t n, const Errors& e, double paper) {
  std::printf(
      "%-10s %6zu  max %.3e  rms %.3e  (paper %s)  normal max %.2e rms %.2e deg  "
      "fallback %zu failed %zu  detect %.1f us, reconstruct %.1f us\n",
      name, n, e.max_rel, e.rms_rel, paper > 0 ? std::to_string(paper).c_str() : "-", e.max_angle,
      e.rms_angle, e.fallback, e.failed, e.detect_us, e.reconstruct_us);
}
void print_order(const char* name, std::size_t n0, double e0, std::size_t n1, double e1) {
  // Spacing d ~ N^-1/2: order = log(e0 / e1) / log(d0 / d1).
  std::printf("%-10s order %zu -> %zu: %.2f\n", name, n0, n1,
              std::log(e0 / e1) / std::log(std::sqrt(static_cast<double>(n1) / n0)));
}

// Paper Fig 8: max relative error of the curvature of the unit sphere.
constexpr std::size_t kCounts[3] = {1220, 4927, 19932};
constexpr double kPaperError[3] = {0.0296, 0.0142, 0.00697};

void shell_convergence(int counts) {
  std::vector<Errors> paper, high;
  for (int c = 0; c < counts; ++c) {
    const SampleSet<3> set = outer_owned(sample_ball<3>(Layout::kShell, kCounts[c]), 3.0);
    paper.push_back(curvature_errors(set, Reconstruction::kPaper, true));
    high.push_back(curvature_errors(set, Reconstruction::kHighOrder, true));
    print_row("kPaper", kCounts[c], paper.back(), kPaperError[c]);
    print_row("kHighOrder", kCounts[c], high.back(), 0.0);
  }
  for (int c = 0; c + 1 < counts; ++c) {
    print_order("kPaper", kCounts[c], paper[c].max_rel, kCounts[c + 1], paper[c + 1].max_rel);
    print_order("kHighOrder", kCounts[c], high[c].max_rel, kCounts[c + 1], high[c + 1].max_rel);
    print_order("paper", kCounts[c], kPaperError[c], kCounts[c + 1], kPaperError[c + 1]);
  }
  for (int c = 0; c < counts; ++c) {
    // Reproduces the paper: within 10 % of Fig 8's values (measured: 0.89x, 1.05x, 0.83x; the
    // worst particles sit near the poles of the golden spiral).
    EXPECT_LT(paper[c].max_rel, 1.1 * kPaperError[c]) << kCounts[c];
    EXPECT_LT(high[c].max_rel, 0.1 * paper[c].max_rel) << kCounts[c];
    EXPECT_EQ(paper[c].failed + high[c].failed + paper[c].fallback + high[c].fallback, 0u);
    if (kCounts[c] >= 4927) {
      EXPECT_LT(paper[c].max_angle, 1.0);
      EXPECT_LT(high[c].max_angle, 1.0);
    }
  }
  if (counts >= 2) {
    EXPECT_GT(std::log(paper[0].max_rel / paper[counts - 1].max_rel) /
                  std::log(std::sqrt(double(kCounts[counts - 1]) / kCounts[0])),
              0.7);  // first order, as the paper's
    EXPECT_GT(std::log(high[0].max_rel / high[counts - 1].max_rel) /
                  std::log(std::sqrt(double(kCounts[counts - 1]) / kCounts[0])),
              2.5);
  }
}

// The lattice clipped to the ball: a staircase surface, and the numbers say so. Loose bound:
// steps of height d over lateral distances of at least d bound the fitted second derivatives
// by about 1/d, i.e. a relative error in H below R / d; normals stay within 45 degrees.
void lattice_errors(int counts) {
  for (int c = 0; c < counts; ++c) {
    const SampleSet<3> set = outer_owned(sample_ball<3>(Layout::kLattice, kCounts[c]), 3.0);
    for (Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
      const Errors e = curvature_errors(set, rec, false);
      print_row(rec == Reconstruction::kPaper ? "lat kPaper" : "lat kHigh", kCounts[c], e, 0.0);
      EXPECT_EQ(e.failed, 0u);
      EXPECT_LT(e.max_rel, set.radius / set.spacing);
      EXPECT_LT(e.max_angle, 45.0);
    }
  }
}

TEST(Surface3DCurvature, ShellLayoutPaperAndHighOrder) { shell_convergence(2); }
TEST(Surface3DCurvature, LatticeLayout) { lattice_errors(1); }
TEST(Surface3DFull, ShellLayoutPaperAndHighOrder) { shell_convergence(3); }
TEST(Surface3DFull, LatticeLayout) { lattice_errors(3); }

// ---------------------------------------------------------------------------------------------

TEST(Surface3DThreads, SameResultsWithOneAndTwoThreads) {
  const int before = omp_get_max_threads();
  std::vector<ParticleStore<3>> inputs;
  std::vector<double> spacing;
  {
    auto set = sample_ball<3>(Layout::kShell, 1220);
    inputs.push_back(set.store);
    spacing.push_back(set.spacing);
  }
  inputs.push_back(lattice_block(12, 12, 12, 1.0, 0.2, 77));
  spacing.push_back(1.0);
  for (std::size_t c = 0; c < inputs.size(); ++c) {
    for (Reconstruction rec : {Reconstruction::kPaper, Reconstruction::kHighOrder}) {
      ParticleStore<3> one = inputs[c], two = inputs[c];
      std::vector<FitStatus> s1, s2;
      omp_set_num_threads(1);
      detect(one, spacing[c], kRadius, rec, true, &s1);
      omp_set_num_threads(2);
      detect(two, spacing[c], kRadius, rec, true, &s2);
      EXPECT_EQ(one.surface, two.surface);
      EXPECT_EQ(one.normal, two.normal);  // bitwise
      EXPECT_EQ(one.curvature, two.curvature);
      EXPECT_EQ(s1, s2);
    }
  }
  omp_set_num_threads(before);
}

}  // namespace
}  // namespace meniscus
