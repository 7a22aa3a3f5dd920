// meniscus curvature --dim {2|3} --surface-particles N [--layout shell|lattice]
//                    [--reconstruction paper|high_order|least_squares] [--detection-radius R] [--json]
// Detection and reconstruction on a disc / ball of radius 1, scored against the truth.
#include <fmt/format.h>

#include <map>
#include <memory>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "meniscus/case/case.hpp"
#include "meniscus/surface/curvature_check.hpp"

namespace meniscus {

void register_curvature(CLI::App& app, Commands& commands) {
  struct Options {
    int dim = 2;
    std::size_t surface_particles = 125;
    Layout layout = Layout::kShell;
    Reconstruction reconstruction = Reconstruction::kPaper;
    double detection_radius = SurfaceCaseParams{}.detection_radius;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "curvature", "Curvature and normal errors of the interface reconstruction on a circle or sphere of radius 1");
  sub->add_option("--dim", o->dim, "Dimension")->check(CLI::IsMember({2, 3}))->capture_default_str();
  sub->add_option("--surface-particles,-n", o->surface_particles, "About how many particles on the surface")
      ->check(CLI::Range(std::size_t{8}, std::size_t{5000000}))
      ->capture_default_str();
  sub->add_option("--layout", o->layout, "shell (rings / spherical shells) or lattice (clipped Cartesian lattice)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Layout>{{"shell", Layout::kShell}, {"lattice", Layout::kLattice}}))
      ->capture_default_str();
  sub->add_option("--reconstruction", o->reconstruction, "paper, high_order or least_squares")
      ->transform(CLI::CheckedTransformer(std::map<std::string, Reconstruction>{
          {"paper", Reconstruction::kPaper},
          {"high_order", Reconstruction::kHighOrder},
          {"least_squares", Reconstruction::kLeastSquares}}))
      ->capture_default_str();
  sub->add_option("--detection-radius", o->detection_radius, "Coverage radius r / h")
      ->check(CLI::Range(0.5, 1.5))
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object");
  commands.entries.emplace_back(sub, [o]() {
    const CurvatureReport r =
        o->dim == 2 ? check_curvature<2>(o->layout, o->surface_particles, o->reconstruction, o->detection_radius)
                    : check_curvature<3>(o->layout, o->surface_particles, o->reconstruction, o->detection_radius);
    if (o->json) {
      std::printf("%s\n", curvature_report_json(r).c_str());
      return kExitOk;
    }
    std::printf("%s", fmt::format(
        "{}D {} layout, {} reconstruction, detection radius {} h\n"
        "particles {}, spacing {:.4g}\n"
        "surface particles {} (scored {}), false surface {}, missed surface {}\n"
        "mean curvature relative error: max {:.3e}, rms {:.3e}\n"
        "normal angle error: max {:.3f} deg\n"
        "fits: {} fallback, {} failed; detection {:.3g} s, reconstruction {:.3g} s\n",
        r.dimension, r.layout == Layout::kShell ? "shell" : "lattice",
        reconstruction_name(r.reconstruction), r.detection_radius, r.particles,
        r.spacing, r.surface_particles, r.scored, r.false_surface, r.missed_surface, r.max_rel_error,
        r.rms_rel_error, r.max_normal_error_deg, r.fallback_fits, r.failed_fits, r.detect_seconds,
        r.reconstruct_seconds).c_str());
    return kExitOk;
  });
}

}  // namespace meniscus
