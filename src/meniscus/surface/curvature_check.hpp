#pragma once
// Detection and reconstruction scored against the geometric truth on a disc / ball of radius 1
// (the paper's Figs 5-8): the command `meniscus curvature`, the tests and docs/validation.md use
// it. Curvature errors are relative errors of the mean curvature (kappa / (Dim - 1) against
// 1 / R), taken over the particles that are on the surface by truth and flagged by detection.
#include <cstddef>

#include "meniscus/surface/free_surface.hpp"
#include "meniscus/surface/sample_layouts.hpp"

namespace meniscus {

struct CurvatureReport {
  int dimension = 0;
  Layout layout = Layout::kShell;
  Reconstruction reconstruction = Reconstruction::kPaper;
  double detection_radius = 0.0;
  std::size_t particles = 0;
  double spacing = 0.0;
  std::size_t surface_particles = 0;  // flagged by detection
  std::size_t scored = 0;             // flagged and on the surface by truth
  double max_rel_error = 0.0;
  double rms_rel_error = 0.0;
  double max_normal_error_deg = 0.0;
  std::size_t false_surface = 0;   // flagged, interior by truth
  std::size_t missed_surface = 0;  // on the surface by truth, not flagged
  std::size_t fallback_fits = 0;
  std::size_t failed_fits = 0;
  double detect_seconds = 0.0;
  double reconstruct_seconds = 0.0;
};

template <int Dim>
CurvatureReport check_curvature(Layout layout, std::size_t surface_particles,
                                Reconstruction reconstruction, double detection_radius);

// One JSON object with the keys of the command's --json output (and the rest of the report).
std::string curvature_report_json(const CurvatureReport& r);

}  // namespace meniscus
