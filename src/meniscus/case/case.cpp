#include "meniscus/case/case.hpp"

#include <algorithm>
#include <stdexcept>

namespace meniscus {

CaseError::CaseError(std::string file, std::string key, std::string reason)
    : std::runtime_error(file + ": " + key + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

bool Case::wants(const std::string& format) const {
  return std::find(output.formats.begin(), output.formats.end(), format) != output.formats.end();
}

bool DomainParams::has_box() const {
  const auto nonzero = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  };
  return nonzero(box_min) || nonzero(box_max);
}

void apply_method_preset(Case& c) {
  if (c.method == kDefaultMethod) {
    c.discretization = DiscretizationParams{.spacing = c.discretization.spacing,
                                            .smoothing_ratio = c.discretization.smoothing_ratio,
                                            .xsph_epsilon = c.discretization.xsph_epsilon,
                                            .reorder_every = c.discretization.reorder_every};
    c.surface = SurfaceCaseParams{.model = c.surface.model};
    c.relax = RelaxParams{};
    // The choices the dimension decides (docs/method.md, "The method as it runs"): in 3D the
    // packed fill's band under its held outer layer starts out of balance and shifting at 0.1
    // feeds energy into the cube and the drops; in 2D the concentric rings resist mode 2 and
    // shifting at 0.01 lets the collisions' necks tear.
    c.discretization.shifting = c.dimension == 2 ? 0.1 : 0.01;
    for (BodySpec& b : c.bodies) b.fill = c.dimension == 2 ? "packed" : "relaxed";
    return;
  }
  if (c.method != kPaperMethod) {
    throw std::invalid_argument("apply_method_preset: unknown method " + c.method);
  }
  DiscretizationParams& d = c.discretization;
  d.density = "summation";
  d.viscous_gradient = "plain";
  d.density_diffusion = 0.0;
  d.density_diffusion_form = "laplacian";
  d.tensile_correction = 0.0;
  d.shifting = 0.0;
  d.shifting_correction = "none";
  SurfaceCaseParams& s = c.surface;
  s.detection = "per_evaluation";
  s.detection_radius = 1.0;
  s.reconstruction = "paper";
  s.momentum_correction = "none";
  s.delta = "spacing";
  s.frame = "paper";
  c.relax = RelaxParams{};
  c.relax.capillary_times = 0.0;
  for (BodySpec& b : c.bodies) b.fill = "lattice";
}

}  // namespace meniscus
