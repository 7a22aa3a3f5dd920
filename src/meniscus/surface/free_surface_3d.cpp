// FreeSurface<3>: Haque-Dilts sphere coverage (sphere_coverage.hpp) and the MLS interface fit
// (interface_fit_3d.hpp), Zhang (2010) sections 2.2.1-2.2.3.
//
// Neighbour lists: detect() needs radius >= 2r (it throws std::invalid_argument otherwise).
// reconstruct() needs the neighbours within 2h (for O') and the surface neighbours within the
// MLS reach (3h for kPaper, 4h for kHighOrder, twice that for the wide fallback). When the lists
// given are shorter than that, as a simulation's are (lists to 3h for every particle would
// triple the cost of every pair loop), it adds the far surface neighbours from a list of its own
// over the surface particles only. Recommended detection radius r = 1.1 h
// (tests/surface_3d_test.cpp).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "meniscus/surface/far_surface_neighbours.hpp"
#include "meniscus/surface/free_surface.hpp"
#include "meniscus/surface/interface_fit_3d.hpp"
#include "meniscus/surface/sphere_coverage.hpp"

namespace meniscus {

// Geodesic grid of the coverage pre-filter: 162 directions, delta = 10.8 degrees. Measured in
// tests/surface_3d_test.cpp: it proves nearly every interior particle covered for r >= h on
// lattices and shells, 4-10x cheaper than the exact test; finer grids cost more than they save.
constexpr int kCertificateFrequency = 4;

template <>
struct SurfaceWorkspace<3> {
  CoverageCertificate certificate = CoverageCertificate::geodesic(kCertificateFrequency);
  std::vector<SphereCoverageScratch> coverage;  // per thread
  std::vector<InterfaceFitScratch> fit;         // per thread
  std::vector<Vec<3>> detection_normal;         // coverage directions, read while normals change
  std::vector<FitStatus> status;
  FarSurfaceNeighbours<3> far;  // for fits that reach beyond the lists they are given
  std::vector<std::vector<std::uint32_t>> merged;  // per thread: a row plus far surface neighbours
};

namespace {

void require_radius(const CellList<3>& cells, double needed, const char* what) {
  // The lists hold neighbours closer than cells.radius(); `needed` must not exceed it.
  if (cells.radius() < needed * (1.0 - 1e-12)) {
    throw std::invalid_argument(std::string("free surface (3D): ") + what +
                                " needs neighbour lists of radius " + std::to_string(needed) +
                                ", built with " + std::to_string(cells.radius()));
  }
}

// The certificate's first try uses the caps of the neighbours closer than near_fraction * 2 r.
// The best reach depends on how many spacings r is. Detection time of the paper's cases over
// their first 30-60 steps, one thread: r = dx (3D drop) 0.6 / 0.7 / 0.8 / 0.9 -> 3.21 / 2.96 /
// 2.80 / 2.86 s; r = 1.15 dx (same drop) 0.55 / 0.65 / 0.75 -> 2.53 / 2.29 / 2.46 s; r = 1.3 dx
// (cube) 0.4 / 0.5 / 0.6 -> 2.02 / 2.03 / 2.33 s and (head-on collision) 0.45 / 0.5 / 0.6 ->
// 3.87 / 3.42 / 3.55 s. This line through the three optima; the result does not depend on it.
double near_fraction(double radius, double spacing) {
  return std::clamp(1.8 - radius / spacing, 0.4, 0.9);
}

// With no neighbour within 2 r the uncovered set (the whole sphere) has no boundary; such a
// particle counts a great circle, the boundary of a half-uncovered sphere.
constexpr double kIsolatedRim = 6.283185307179586;

// store.exposure's reference: the boundary length of the uncovered set of a particle in the
// top layer of a cubic lattice of spacing dx filling z <= 0.
double flat_face_rim(double radius, double spacing) {
  std::vector<Vec<3>> points{Vec<3>::Zero()};
  const int reach = static_cast<int>(std::ceil(2.0 * radius / spacing));
  for (int a = -reach; a <= reach; ++a) {
    for (int b = -reach; b <= reach; ++b) {
      for (int c = -reach; c <= 0; ++c) {
        if (a != 0 || b != 0 || c != 0) points.emplace_back(a * spacing, b * spacing, c * spacing);
      }
    }
  }
  std::vector<std::uint32_t> row(points.size() - 1);
  for (std::size_t k = 0; k < row.size(); ++k) row[k] = static_cast<std::uint32_t>(k + 1);
  SphereCoverageScratch scratch;
  scratch.reserve(row.size());
  const CoverageResult c = sphere_coverage(points[0], row, points, radius, scratch);
  return c.caps == 0 ? kIsolatedRim : c.rim_length;
}

}  // namespace

template <>
FreeSurface<3>::FreeSurface(const SurfaceParams& params)
    : params_(params), work_(std::make_unique<SurfaceWorkspace<3>>()) {
  if (!(params.smoothing_length > 0.0)) {
    throw std::invalid_argument("free surface (3D): smoothing_length must be > 0");
  }
  if (!(params.detection_radius > 0.0)) {
    throw std::invalid_argument("free surface (3D): detection_radius must be > 0");
  }
  const double spacing = params.spacing > 0.0 ? params.spacing : params.smoothing_length;
  const double r = params.detection_radius * params.smoothing_length;
  flat_face_exposure_ = flat_face_rim(r, spacing);
  work_->certificate.near_fraction = near_fraction(r, spacing);
}

template <>
FreeSurface<3>::~FreeSurface() = default;
template <>
FreeSurface<3>::FreeSurface(FreeSurface&&) noexcept = default;
template <>
FreeSurface<3>& FreeSurface<3>::operator=(FreeSurface&&) noexcept = default;

template <>
void FreeSurface<3>::detect(ParticleStore<3>& store, const CellList<3>& cells) {
  const double r = params_.detection_radius * params_.smoothing_length;
  require_radius(cells, 2.0 * r, "detection");
  const std::size_t owned = store.owned;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (work_->coverage.size() < threads) work_->coverage.resize(threads);
  const std::size_t longest = cells.longest_row();
  for (auto& s : work_->coverage) s.reserve(longest);
  const std::span<const Vec<3>> positions(store.position);
  // Each particle's result depends on its own neighbour row only: any schedule gives the same.
#pragma omp parallel for schedule(dynamic, 32)
  for (std::size_t i = 0; i < owned; ++i) {
    SphereCoverageScratch& s = work_->coverage[static_cast<std::size_t>(omp_get_thread_num())];
    const CoverageResult c = sphere_coverage(positions[i], cells.neighbours(i), positions, r, s,
                                             &work_->certificate, store.surface[i] != 0);
    store.surface[i] = c.uncovered ? 1 : 0;
    store.normal[i] = c.uncovered ? c.outward : Vec<3>::Zero();
    store.exposure[i] =
        c.uncovered ? (c.caps == 0 ? kIsolatedRim : c.rim_length) / flat_face_exposure_ : 0.0;
  }
}

template <>
void FreeSurface<3>::reconstruct(ParticleStore<3>& store, const CellList<3>& cells) {
  const double h = params_.smoothing_length;
  FitParams fp = fit_params(params_.reconstruction, h);
  fp.plane_frame_below_cosine = params_.plane_frame_below_cosine;
  require_radius(cells, 2.0 * h, "reconstruction (local frame)");
  const double needed = reconstruction_radius(params_.reconstruction, h);
  const bool extend = cells.radius() < needed * (1.0 - 1e-12);
  const std::size_t owned = store.owned;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (work_->fit.size() < threads) work_->fit.resize(threads);
  if (work_->merged.size() < threads) work_->merged.resize(threads);
  std::size_t longest = cells.longest_row();
  if (extend) {
    // The wider-stencil fallback reaches up to twice the nominal support.
    fp.wide_support = 2.0 * fp.support;
    work_->far.build(store, fp.wide_support);
    longest += work_->far.longest_row();
    for (auto& m : work_->merged) m.reserve(longest);
  } else {
    fp.wide_support = std::min(cells.radius(), 2.0 * fp.support);
  }
  for (auto& s : work_->fit) s.reserve(longest);
  // Neighbours read the coverage directions while this loop overwrites store.normal.
  work_->detection_normal.assign(store.normal.begin(), store.normal.end());
  work_->status.resize(owned);
  const std::span<const Vec<3>> positions(store.position);
  const std::span<const std::uint8_t> surface(store.surface);
  const std::span<const Vec<3>> detected(work_->detection_normal);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t i = 0; i < owned; ++i) {
    if (!store.surface[i]) {
      store.normal[i] = Vec<3>::Zero();
      store.curvature[i] = 0.0;
      work_->status[i] = FitStatus::kOk;
      continue;
    }
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    InterfaceFitScratch& s = work_->fit[thread];
    std::span<const std::uint32_t> row = cells.neighbours(i);
    if (extend) {
      // The row, then the surface neighbours it does not reach (in the surface list's order).
      row = work_->far.extend(i, row, positions, cells.radius(), work_->merged[thread]);
    }
    const InterfaceFit f = fit_interface_3d(i, positions, surface, detected, row, fp, s);
    store.normal[i] = f.normal;
    store.curvature[i] = f.curvature;
    work_->status[i] = f.status;
  }
}

template <>
const std::vector<FitStatus>& FreeSurface<3>::fit_status() const {
  return work_->status;
}

}  // namespace meniscus
