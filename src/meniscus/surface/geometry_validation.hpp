#pragma once
// The geometry validation report (`meniscus validate-geometry`, docs/validation/geometry.md):
//   (a) curvature: check_curvature on circles and spheres of radius 1 over a range of surface
//       particle counts, shell and lattice layouts, paper and high-order reconstructions, with
//       the convergence order of each series and the paper's Fig 6 / Fig 8 numbers beside ours;
//   (b) detection: misclassification of the coverage test on jittered square / cubic blocks,
//       against the outer layer of the unjittered block, over jitter amplitudes and radii;
//   (c) the cost per particle of detection and reconstruction.
// run_geometry_validation computes everything; write_geometry_validation writes geometry.md,
// geometry.json and the two error plots. Every random number comes from fixed seeds.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "meniscus/surface/curvature_check.hpp"

namespace meniscus {

struct GeometryValidationOptions {
  // (a) surface particle counts; the paper's are 62, 125, 251 (2D) and 1220, 4927, 19932 (3D).
  std::vector<std::size_t> counts_2d = {31, 62, 125, 251, 502, 1004};
  std::vector<std::size_t> counts_3d = {305, 1220, 4927, 19932};
  double detection_radius = 1.0;  // r / h for the curvature runs (the case default)
  // (b) jitter amplitudes (fraction of dx, each coordinate uniform in +-jitter dx) and radii.
  std::vector<double> jitters = {0.0, 0.05, 0.10, 0.20, 0.30};
  std::vector<double> radii = {0.8, 0.9, 1.0, 1.1, 1.2, 1.5};
  int block_2d = 40;  // particles per side of the square block
  int seeds_2d = 8;
  int block_3d = 16;  // per side of the cubic block
  int seeds_3d = 4;
  // A curvature run whose peak resident memory is predicted (from the previous count of the
  // series) above this is skipped, with a note.
  std::size_t memory_limit_bytes = std::size_t{4} << 30;
  bool quick = false;  // recorded in the report

  static GeometryValidationOptions full() { return {}; }
  // The two smallest counts per dimension and fewer jitter seeds: seconds, for a test.
  static GeometryValidationOptions quick_mode();
};

struct CurvatureRun {
  std::size_t requested = 0;     // N asked of sample_ball
  std::size_t true_surface = 0;  // on the surface by truth (the lattice count is only near N)
  CurvatureReport report;
  std::size_t peak_rss_bytes = 0;  // during this run (process peak so far where not resettable)
  double seconds = 0.0;            // wall time, sampling included
  bool skipped = false;
  std::string note;
};

struct CurvatureSeries {
  int dimension = 2;
  Layout layout = Layout::kShell;
  Reconstruction reconstruction = Reconstruction::kPaper;
  std::vector<CurvatureRun> runs;  // ascending counts
  // Convergence order in the spacing d, p = ln(e_k / e_k+1) / ln(d_k / d_k+1) of the max
  // relative error between successive runs (NaN where undefined), and the least-squares slope of
  // ln e against ln d over all runs. In N: d ~ 1/N (2D), d ~ N^(-1/2) (3D).
  std::vector<double> orders;
  double overall_order = 0.0;
  std::string name() const;  // "2D shell paper"
};

// The paper's max relative errors of the mean curvature (Figs 6 and 8).
struct PaperPoint {
  int dimension;
  std::size_t surface_particles;
  double max_rel_error;
};
const std::vector<PaperPoint>& paper_curvature_points();

struct JitterCell {
  double jitter = 0.0;
  double radius = 0.0;
  std::size_t particles = 0;     // summed over seeds
  std::size_t true_surface = 0;  // outer layer of the unjittered block, summed over seeds
  std::size_t false_surface = 0;
  std::size_t missed_surface = 0;
  double detect_seconds = 0.0;
};

struct JitterStudy {
  int dimension = 2;
  int block = 0;  // per side
  int seeds = 0;
  std::vector<JitterCell> cells;  // jitter-major, then radius
};

struct GeometryValidation {
  GeometryValidationOptions options;
  std::vector<CurvatureSeries> curvature;  // 2D then 3D; shell/lattice x paper/high_order
  std::vector<JitterStudy> jitter;         // 2D, 3D
  int threads = 1;
  double total_seconds = 0.0;
  std::vector<std::string> notes;  // skipped runs and similar
};

// Progress lines ("2D shell paper N=125: ...") go to `progress` when given.
GeometryValidation run_geometry_validation(
    const GeometryValidationOptions& options,
    const std::function<void(const std::string&)>& progress = {});

// The series for (dim, layout, reconstruction), or nullptr.
const CurvatureSeries* find_series(const GeometryValidation& v, int dimension, Layout layout,
                                   Reconstruction reconstruction);

std::string geometry_markdown(const GeometryValidation& v);
std::string geometry_json(const GeometryValidation& v);

// Creates `dir` and writes geometry.md, geometry.json, curvature_error_2d.png and
// curvature_error_3d.png there, each atomically. Returns the paths written.
std::vector<std::filesystem::path> write_geometry_validation(const std::filesystem::path& dir,
                                                             const GeometryValidation& v);

}  // namespace meniscus
