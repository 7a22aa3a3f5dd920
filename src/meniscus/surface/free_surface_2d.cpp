// FreeSurface<2>: Dilts arc coverage (arc_coverage.hpp) and the Lagrange interface fit
// (interface_fit_2d.hpp), parallel over particles. Each particle reads only its own neighbour
// row and writes only its own fields, so the result does not depend on the thread count.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "meniscus/surface/arc_coverage.hpp"
#include "meniscus/surface/far_surface_neighbours.hpp"
#include "meniscus/surface/free_surface.hpp"
#include "meniscus/surface/interface_fit_2d.hpp"

namespace meniscus {

template <>
struct SurfaceWorkspace<2> {
  // Room for the neighbourhoods of a compressed lattice at r = 2h; more only if ever needed.
  static constexpr std::size_t kInitialCapacity = 128;

  struct Thread {
    std::vector<Arc> arcs;
    std::vector<StencilPoint> stencil;
    std::vector<std::uint32_t> merged;  // a row plus far surface neighbours
  };
  std::vector<Thread> threads;
  std::vector<FitStatus> status;
  ArcCertificate certificate;  // proves most interior particles covered before the sweep
  std::vector<Vec<2>> face;  // detection directions, read by the neighbours' fits
  FarSurfaceNeighbours<2> far;  // kLeastSquares' stencil reaches beyond the lists' 2h

  // One buffer set per OpenMP thread, created on the first call (and again only if the thread
  // count grows), so the time loop allocates nothing.
  void ensure_threads() {
    const auto n = static_cast<std::size_t>(omp_get_max_threads());
    while (threads.size() < n) {
      Thread t;
      t.arcs.reserve(kInitialCapacity);
      t.stencil.reserve(kInitialCapacity);
      threads.push_back(std::move(t));
    }
  }
};

namespace {

void check_reach(const CellList<2>& cells, const ParticleStore<2>& store, double needed,
                 const char* what) {
  // The lists may be longer than needed (distances are checked here) but not shorter.
  if (cells.radius() < needed * (1.0 - 1e-12)) {
    throw std::invalid_argument("free surface: neighbour lists built with radius " +
                                std::to_string(cells.radius()) + " but " + what + " needs " +
                                std::to_string(needed));
  }
  if (cells.owned() != store.owned) {
    throw std::invalid_argument("free surface: neighbour lists do not match the particle store");
  }
}

// store.exposure's reference: the uncovered arc of a particle in the top row of a square
// lattice of spacing dx filling y <= 0.
double flat_face_arc(double radius, double spacing) {
  std::vector<Vec<2>> points{Vec<2>::Zero()};
  const int reach = static_cast<int>(std::ceil(2.0 * radius / spacing));
  for (int a = -reach; a <= reach; ++a) {
    for (int b = -reach; b <= 0; ++b) {
      if (a != 0 || b != 0) points.emplace_back(a * spacing, b * spacing);
    }
  }
  std::vector<std::uint32_t> row(points.size() - 1);
  for (std::size_t k = 0; k < row.size(); ++k) row[k] = static_cast<std::uint32_t>(k + 1);
  std::vector<Arc> arcs;
  return particle_coverage(points, 0, row, radius, arcs).gap_total;
}

}  // namespace

template <>
FreeSurface<2>::FreeSurface(const SurfaceParams& params)
    : params_(params), work_(std::make_unique<SurfaceWorkspace<2>>()) {
  if (!(params.smoothing_length > 0.0)) {
    throw std::invalid_argument("free surface: smoothing_length must be positive");
  }
  if (!(params.detection_radius > 0.0)) {
    throw std::invalid_argument("free surface: detection_radius must be positive");
  }
  const double spacing = params.spacing > 0.0 ? params.spacing : params.smoothing_length;
  flat_face_exposure_ = flat_face_arc(params.detection_radius * params.smoothing_length, spacing);
}

template <>
FreeSurface<2>::~FreeSurface() = default;

template <>
FreeSurface<2>::FreeSurface(FreeSurface&& other) noexcept
    : params_(other.params_),
      work_(std::move(other.work_)),
      flat_face_exposure_(other.flat_face_exposure_) {}

template <>
FreeSurface<2>& FreeSurface<2>::operator=(FreeSurface&& other) noexcept {
  params_ = other.params_;
  work_ = std::move(other.work_);
  flat_face_exposure_ = other.flat_face_exposure_;
  return *this;
}

template <>
void FreeSurface<2>::detect(ParticleStore<2>& store, const CellList<2>& cells) {
  const double r = params_.detection_radius * params_.smoothing_length;
  check_reach(cells, store, 2.0 * r, "the coverage test (2 r)");
  work_->ensure_threads();
  const std::span<const Vec<2>> positions(store.position);
  const auto owned = static_cast<std::ptrdiff_t>(store.owned);
#pragma omp parallel
  {
    auto& arcs = work_->threads[static_cast<std::size_t>(omp_get_thread_num())].arcs;
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < owned; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (work_->certificate.covered(positions, i, cells.neighbours(i), r)) {
        store.surface[i] = 0;
        store.exposure[i] = 0.0;
        store.normal[i] = Vec<2>::Zero();
        continue;
      }
      const ArcCoverage c = particle_coverage(positions, i, cells.neighbours(i), r, arcs);
      store.surface[i] = c.covered ? 0 : 1;
      store.exposure[i] = c.covered ? 0.0 : c.gap_total / flat_face_exposure_;
      // The middle of the widest uncovered arc: the fallback normal of the reconstruction.
      store.normal[i] = !c.covered && c.has_direction ? direction_of(c.gap_middle) : Vec<2>::Zero();
    }
  }
}

template <>
void FreeSurface<2>::reconstruct(ParticleStore<2>& store, const CellList<2>& cells) {
  const double h = params_.smoothing_length;
  check_reach(cells, store, 2.0 * h, "the interface fit (2 h)");
  work_->ensure_threads();
  work_->status.resize(store.owned);
  const auto owned = static_cast<std::ptrdiff_t>(store.owned);
  const Reconstruction method = params_.reconstruction;
  // The fits overwrite store.normal; the face test of kLeastSquares needs the detection
  // directions of the neighbours, so they are copied first.
  std::span<const Vec<2>> face;
  bool extend = false;
  if (method == Reconstruction::kLeastSquares) {
    work_->face.resize(store.size());
    std::copy(store.normal.begin(), store.normal.end(), work_->face.begin());
    face = work_->face;
    const double reach = kLeastSquaresReach * h;
    extend = cells.radius() < reach * (1.0 - 1e-12);
    if (extend) {
      work_->far.build(store, reach);
      const std::size_t longest = work_->far.longest_row() + cells.longest_row();
      for (auto& t : work_->threads) {
        t.merged.reserve(longest);
        t.stencil.reserve(longest);
      }
    }
  }
  const std::span<const Vec<2>> positions(store.position);
#pragma omp parallel
  {
    auto& thread = work_->threads[static_cast<std::size_t>(omp_get_thread_num())];
    auto& stencil = thread.stencil;
#pragma omp for schedule(static)
    for (std::ptrdiff_t k = 0; k < owned; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!store.surface[i]) {
        store.normal[i] = Vec<2>::Zero();
        store.curvature[i] = 0.0;
        work_->status[i] = FitStatus::kOk;
        continue;
      }
      // store.normal holds the detection direction here (or the previous fit's normal).
      std::span<const std::uint32_t> row = cells.neighbours(i);
      if (extend) row = work_->far.extend(i, row, positions, cells.radius(), thread.merged);
      const InterfaceFit fit = fit_interface_2d(store, i, row, h, method, store.normal[i], stencil, face);
      store.normal[i] = fit.normal;
      store.curvature[i] = fit.curvature;
      work_->status[i] = fit.status;
    }
  }
}

template <>
const std::vector<FitStatus>& FreeSurface<2>::fit_status() const {
  return work_->status;
}

}  // namespace meniscus
