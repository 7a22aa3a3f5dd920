#include "meniscus/surface/curvature_check.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <numbers>

#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

template <int Dim>
CurvatureReport check_curvature(Layout layout, std::size_t surface_particles,
                                Reconstruction reconstruction, double detection_radius) {
  using Clock = std::chrono::steady_clock;
  SampleSet<Dim> sample = sample_ball<Dim>(layout, surface_particles);
  ParticleStore<Dim>& store = sample.store;
  const SurfaceParams params{detection_radius, reconstruction, sample.spacing};
  FreeSurface<Dim> surface(params);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, surface_search_radius<Dim>(params) * 1.04);

  const auto t0 = Clock::now();
  surface.detect(store, cells);
  const auto t1 = Clock::now();
  surface.reconstruct(store, cells);
  const auto t2 = Clock::now();

  CurvatureReport r;
  r.dimension = Dim;
  r.layout = layout;
  r.reconstruction = reconstruction;
  r.detection_radius = detection_radius;
  r.particles = store.owned;
  r.spacing = sample.spacing;
  r.detect_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.reconstruct_seconds = std::chrono::duration<double>(t2 - t1).count();
  const double mean_curvature_truth = 1.0 / sample.radius;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < store.owned; ++i) {
    const bool flagged = store.surface[i] != 0;
    r.surface_particles += flagged ? 1 : 0;
    if (surface.fit_status()[i] == FitStatus::kFallback) ++r.fallback_fits;
    if (surface.fit_status()[i] == FitStatus::kFailed) ++r.failed_fits;
    if (sample.truth[i] == Truth::kInterior && flagged) ++r.false_surface;
    if (sample.truth[i] != Truth::kSurface) continue;
    if (!flagged) {
      ++r.missed_surface;
      continue;
    }
    ++r.scored;
    const double mean_curvature = store.curvature[i] / (Dim - 1);
    const double error = std::abs(mean_curvature - mean_curvature_truth) / mean_curvature_truth;
    r.max_rel_error = std::max(r.max_rel_error, error);
    sum2 += error * error;
    const Vec<Dim> radial = store.position[i].normalized();
    const double cosine = std::clamp(store.normal[i].dot(radial), -1.0, 1.0);
    r.max_normal_error_deg = std::max(r.max_normal_error_deg, std::acos(cosine) * 180.0 / std::numbers::pi);
  }
  r.rms_rel_error = r.scored > 0 ? std::sqrt(sum2 / static_cast<double>(r.scored)) : 0.0;
  return r;
}

std::string curvature_report_json(const CurvatureReport& r) {
  nlohmann::ordered_json j;
  j["surface_particles"] = r.surface_particles;
  j["max_rel_error"] = r.max_rel_error;
  j["rms_rel_error"] = r.rms_rel_error;
  j["max_normal_error_deg"] = r.max_normal_error_deg;
  j["false_surface"] = r.false_surface;
  j["missed_surface"] = r.missed_surface;
  j["dimension"] = r.dimension;
  j["layout"] = r.layout == Layout::kShell ? "shell" : "lattice";
  j["reconstruction"] = reconstruction_name(r.reconstruction);
  j["detection_radius"] = r.detection_radius;
  j["particles"] = r.particles;
  j["spacing"] = r.spacing;
  j["scored"] = r.scored;
  j["fallback_fits"] = r.fallback_fits;
  j["failed_fits"] = r.failed_fits;
  j["detect_seconds"] = r.detect_seconds;
  j["reconstruct_seconds"] = r.reconstruct_seconds;
  return j.dump();
}

template CurvatureReport check_curvature<2>(Layout, std::size_t, Reconstruction, double);
template CurvatureReport check_curvature<3>(Layout, std::size_t, Reconstruction, double);

}  // namespace meniscus
