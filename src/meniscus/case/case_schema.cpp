#include "meniscus/case/case_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace meniscus {
namespace {

Bound above(double v) { return Bound{v, false}; }
Bound at_least(double v) { return Bound{v, true}; }
Bound at_most(double v) { return Bound{v, true}; }
Bound below(double v) { return Bound{v, false}; }

// Accessor helpers: the schema stores plain function pointers (captureless lambdas), which keeps
// the table a constant with no state of its own.
double as_float(const KeyValue& v) { return std::get<double>(v); }
std::int64_t as_integer(const KeyValue& v) { return std::get<std::int64_t>(v); }
const std::string& as_string(const KeyValue& v) { return std::get<std::string>(v); }
const std::vector<double>& as_floats(const KeyValue& v) { return std::get<std::vector<double>>(v); }
const std::vector<std::string>& as_strings(const KeyValue& v) {
  return std::get<std::vector<std::string>>(v);
}

std::vector<KeySpec> build_schema() {
  using P = Presence;
  using T = KeyType;
  std::vector<KeySpec> s;
  auto add = [&s](KeySpec k) { s.push_back(std::move(k)); };

  // ---- top level
  add({.path = "name",
       .type = T::kString,
       .presence = P::kRequired,
       .description = "case name, used for output folders and plot titles",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.name = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.name; }});
  add({.path = "dimension",
       .type = T::kInteger,
       .presence = P::kRequired,
       .choices = {"2", "3"},
       .description = "spatial dimension",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.dimension = static_cast<int>(as_integer(v)); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return static_cast<std::int64_t>(c.dimension);
       }});

  add({.path = "method",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(kDefaultMethod),
       .choices = {kDefaultMethod, kPaperMethod},
       .description = "the method, whose choices every key of [discretization], [surface] and "
                      "[relax] and body.fill not given take: meniscus (the program's, the same for "
                      "every case; docs/method.md) or zhang2010 (the reference paper's as printed: "
                      "summation density, Shepard on the surface, plain viscous gradient, no "
                      "shifting, the 3-point / MLS fit, delta 1/dx, the lattice fill)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.method = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.method; }});

  // ---- [fluid]
  add({.path = "fluid.density",
       .type = T::kFloat,
       .presence = P::kRequired,
       .lower = above(0),
       .unit = "kg/m^3",
       .description = "rest density rho0 (Eq 5)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.fluid.density = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.fluid.density; }});
  add({.path = "fluid.viscosity",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 1.0e-3,
       .lower = at_least(0),
       .unit = "Pa s",
       .description = "dynamic viscosity mu (Eq 6)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.fluid.viscosity = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.fluid.viscosity; }});
  add({.path = "fluid.sound_speed",
       .type = T::kFloat,
       .presence = P::kRequired,
       .lower = above(0),
       .unit = "m/s",
       .description = "artificial sound speed c in p = c^2 (rho - rho0) (Eq 5); >= 10x flow speed",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.fluid.sound_speed = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.fluid.sound_speed; }});
  add({.path = "fluid.surface_tension",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.0,
       .lower = at_least(0),
       .unit = "N/m",
       .description = "surface tension coefficient sigma (Eq 7)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.fluid.surface_tension = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.fluid.surface_tension; }});

  // ---- [discretization]
  add({.path = "discretization.spacing",
       .type = T::kFloat,
       .presence = P::kRequired,
       .lower = above(0),
       .unit = "m",
       .description = "initial particle spacing dx (also the surface delta 1/dx of Eq 7 with "
                      "surface.delta = spacing)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.spacing = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.discretization.spacing; }});
  add({.path = "discretization.smoothing_ratio",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 1.0,
       .lower = at_least(0.5),
       .upper = at_most(3.0),
       .description = "smoothing length h / dx (the paper uses h = dx)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.smoothing_ratio = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.smoothing_ratio;
       }});
  add({.path = "discretization.xsph_epsilon",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.5,
       .lower = at_least(0),
       .upper = at_most(1),
       .description = "XSPH velocity smoothing epsilon (Eq 4)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.xsph_epsilon = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.xsph_epsilon;
       }});
  add({.path = "discretization.reorder_every",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = std::int64_t{50},
       .lower = at_least(0),
       .unit = "steps",
       .description = "interval between spatial reorderings (0: never)",
       .set =
           [](Case& c, std::size_t, const KeyValue& v) {
             c.discretization.reorder_every = static_cast<int>(as_integer(v));
           },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return static_cast<std::int64_t>(c.discretization.reorder_every);
       }});

  add({.path = "discretization.density",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(DiscretizationParams{}.density),
       .choices = {"summation", "continuity"},
       .description = "density: summation (Eq 1, Shepard-normalised on the surface by Eq 2; the "
                      "paper's) or continuity (d rho/dt = sum m_j v_ij . grad W_ij, integrated "
                      "from the initial density; no Shepard step)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.density = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.discretization.density; }});

  add({.path = "discretization.viscous_gradient",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(DiscretizationParams{}.viscous_gradient),
       .choices = {"plain", "corrected"},
       .description = "velocity gradient of the viscous stress (Eq 6): plain (the paper's SPH "
                      "gradient) or corrected (renormalised so that it is exact for linear "
                      "velocity fields also on the free surface; viscous_stress.hpp)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.viscous_gradient = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.viscous_gradient;
       }});

  add({.path = "discretization.density_diffusion",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = DiscretizationParams{}.density_diffusion,
       .lower = at_least(0),
       .upper = at_most(1),
       .description = "delta of the density diffusion added to the continuity equation, "
                      "delta h c Laplacian(rho) (Molteni-Colagrossi delta-SPH; momentum.hpp); "
                      "0 is off, 0.1 the usual value; needs density = continuity",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.density_diffusion = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.density_diffusion;
       }});

  add({.path = "discretization.density_diffusion_form",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string("laplacian"),
       .choices = {"laplacian", "corrected"},
       .description = "form of the density diffusion: laplacian (Molteni-Colagrossi, "
                      "delta h c Laplacian(rho)) or corrected (Antuono et al. 2010: each "
                      "pair's density difference less its part along the renormalised density "
                      "gradients, so that a linear density field, such as an accelerating or "
                      "hydrostatic fluid's, is left alone also where the free surface cuts the "
                      "kernel; momentum.hpp)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.density_diffusion_form = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.density_diffusion_form;
       }});

  add({.path = "discretization.tensile_correction",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = DiscretizationParams{}.tensile_correction,
       .lower = at_least(0),
       .upper = at_most(1),
       .description = "epsilon of Monaghan's (2000) artificial stress against the tensile "
                      "instability: particles under negative pressure repel pairwise by "
                      "epsilon |p| / rho^2 (W(r) / W(dx))^4 added to Eq 3's pressure term, so "
                      "the fluid does not open voids where it is stretched (momentum.hpp); 0 is "
                      "off (the paper's), 0.2 Monaghan's value",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.tensile_correction = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.tensile_correction;
       }});

  add({.path = "discretization.shifting",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = DiscretizationParams{}.shifting,
       .lower = at_least(0),
       .upper = at_most(0.5),
       .description = "particle shifting after each step, dr = -A h^2 grad C, tangential near "
                      "the surface (particle_shifting.hpp); the method's A is 0.1 in 2D and 0.01 "
                      "in 3D (docs/method.md); 0 is the paper's",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.shifting = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.discretization.shifting; }});

  add({.path = "discretization.shifting_correction",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(DiscretizationParams{}.shifting_correction),
       .choices = {"none", "per_piece_angular"},
       .description = "shifting moves particles without their velocities, which changes the "
                      "angular momentum: per_piece_angular removes each connected piece's gain "
                      "sum m dr x v by a rigid rotation of its velocities about its centre of "
                      "mass (angular momentum kept, linear untouched; particle_shifting.hpp); "
                      "none leaves it",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.discretization.shifting_correction = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return c.discretization.shifting_correction;
       }});

  // ---- [surface]
  add({.path = "surface.model",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string("zhang2010"),
       .choices = {"zhang2010", "none"},
       .description = "free-surface treatment: zhang2010 (coverage detection, interface "
                      "reconstruction and the surface force of Eq 7 on the detected particles) "
                      "or none (no detection and no surface force: the bulk scheme alone; Eq 1 "
                      "without Shepard with density = summation)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.surface.model = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.model; }});
  add({.path = "surface.detection",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(SurfaceCaseParams{}.detection),
       .choices = {"per_evaluation", "per_step"},
       .description = "when the coverage test runs: per_step (once per step, on its final "
                      "state, whose flags the next step's predictor evaluation keeps; the "
                      "method's: half the detection time) or per_evaluation (also at the "
                      "predicted state; the paper's)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.surface.detection = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.detection; }});
  add({.path = "surface.detection_radius",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = SurfaceCaseParams{}.detection_radius,
       .lower = above(0.8660254037844386),
       .upper = at_most(2.0),
       .description = "radius of the coverage circle (2D) / sphere (3D) as a ratio to h; above "
                      "sqrt(3)/2, or a cubic lattice's second layer counts as surface (1/sqrt(2) "
                      "in 2D); above 1 the detection searches its own neighbour list to 2r. The "
                      "method's 1.3: at 1 packing holes inside a body count as surface and Eq 7 "
                      "on them feeds energy (docs/method.md); the paper's is 1",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.surface.detection_radius = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.detection_radius; }});
  add({.path = "surface.reconstruction",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(SurfaceCaseParams{}.reconstruction),
       .choices = {"paper", "high_order", "least_squares"},
       .description = "interface fit: paper (3-point Lagrange in 2D, quadratic MLS in 3D), "
                      "high_order, or least_squares (2D: weighted quadratic over all surface "
                      "neighbours of the same face; 3D: the paper's MLS; see docs/validation.md)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.surface.reconstruction = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.reconstruction; }});

  add({.path = "surface.frame",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(SurfaceCaseParams{}.frame),
       .choices = {"paper", "guarded"},
       .description = "3D: the local frame of the MLS fit. paper: z' from O', the centroid of the "
                      "neighbours, to the particle (Eq 24); guarded: the paper's, except where z' "
                      "is more than 45 degrees from the normal of the plane of least squares "
                      "through the particle's surface neighbours of the same face, which is then "
                      "used (on the particle's side). Where the "
                      "neighbours around a surface particle are lopsided (a pole flattened in a "
                      "collision), O' lies beside it, z' nearly in the surface, and the paper "
                      "frame's fit gave curvatures of 100/dx (docs/validation.md)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.surface.frame = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.frame; }});

  add({.path = "surface.momentum_correction",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(SurfaceCaseParams{}.momentum_correction),
       .choices = {"per_piece", "per_piece_angular", "none"},
       .description = "the paper's surface force is not pairwise: per_piece removes each "
                      "connected piece of fluid's net surface force evenly over its surface "
                      "particles (momentum conserved to round-off); per_piece_angular also "
                      "removes its net torque by a rigid-rotation force over them (angular "
                      "momentum too); none keeps Eq 7 as it is",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.surface.momentum_correction = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.momentum_correction; }});

  add({.path = "surface.delta",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(SurfaceCaseParams{}.delta),
       .choices = {"spacing", "patch"},
       .description = "surface delta function of Eq 7: spacing (1/dx, the paper's) or patch "
                      "(the interface area each surface particle carries, measured from the "
                      "spacing of the surface particles around it; surface_force.hpp, the "
                      "method's)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.surface.delta = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.surface.delta; }});
  // ---- [relax]
  add({.path = "relax.packing_sweeps",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = RelaxParams{}.packing_sweeps,
       .lower = at_least(0),
       .upper = at_most(100000),
       .description = "relaxed fill: particle-shifting sweeps that pack curved bodies with a "
                      "smooth outer layer (body_fitted.hpp); 0 leaves the clipped lattice with "
                      "its outer layer projected onto the shape",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.relax.packing_sweeps = as_integer(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.relax.packing_sweeps; }});
  add({.path = "relax.packing_rings",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = std::int64_t{0},
       .lower = at_least(0),
       .upper = at_most(1000),
       .description = "fill = \"packed\": the outer layers that are concentric rings / shells "
                      "(as fill = \"relaxed\") held around the packed core (body_fitted.hpp); "
                      "0 packs the whole body with only its outer layer held to the shape",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.relax.packing_rings = as_integer(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.relax.packing_rings; }});
  add({.path = "relax.capillary_times",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = RelaxParams{}.capillary_times,
       .lower = at_least(0),
       .upper = at_most(1000),
       .description = "packed or relaxed fill of curved bodies with surface tension: before the "
                      "run each is brought towards rest in its equal-volume circle / sphere by "
                      "damped SPH, for at most this many capillary times sqrt(rho R^3 / sigma) "
                      "of the largest such body (R its equal-volume radius; it stops earlier at "
                      "relax.tolerance), then stretched back onto its shape (relax.hpp); 0: none",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.relax.capillary_times = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.relax.capillary_times; }});
  add({.path = "relax.damping",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.02,
       .lower = above(0),
       .upper = below(1),
       .description = "relaxation: velocities are multiplied by (1 - damping) after each step",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.relax.damping = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.relax.damping; }});
  add({.path = "relax.tolerance",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = RelaxParams{}.tolerance,
       .lower = above(0),
       .upper = at_most(1),
       .description = "relaxation stops once the largest speed is below this fraction of the "
                      "capillary speed sqrt(sigma / (rho R)) of the largest relaxed body",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.relax.tolerance = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.relax.tolerance; }});

  // ---- [time]
  add({.path = "time.end",
       .type = T::kFloat,
       .presence = P::kRequired,
       .lower = above(0),
       .unit = "s",
       .description = "simulated end time",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.end = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.end; }});
  add({.path = "time.cfl",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.25,
       .lower = above(0),
       .upper = at_most(1),
       .description = "acoustic limit: dt <= cfl h / c",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.cfl = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.cfl; }});
  add({.path = "time.viscous",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.25,
       .lower = above(0),
       .upper = at_most(1),
       .description = "viscous limit: dt <= viscous h^2 / nu",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.viscous = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.viscous; }});
  add({.path = "time.surface_tension_limit",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.25,
       .lower = above(0),
       .upper = at_most(1),
       .description = "capillary limit: dt <= coef sqrt(rho h^3 / (2 pi sigma))",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.time.surface_tension_limit = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.surface_tension_limit; }});
  add({.path = "time.max_steps",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = std::int64_t{0},
       .lower = at_least(0),
       .unit = "steps",
       .description = "step limit (0: unlimited)",
       .set = [](Case& c, std::size_t,
                 const KeyValue& v) { c.time.max_steps = static_cast<long>(as_integer(v)); },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return static_cast<std::int64_t>(c.time.max_steps);
       }});
  add({.path = "time.step_control",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string("fixed"),
       .choices = {"fixed", "adaptive"},
       .description =
           "fixed: dt from the three limits above, once (the paper's); adaptive: also dt <= cfl h "
           "/ (c + max |v|) and dt <= force sqrt(h / max |a|), recomputed every step",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.step_control = as_string(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.step_control; }});
  add({.path = "time.force",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.25,
       .lower = above(0),
       .upper = at_most(1),
       .description = "acceleration limit of step_control = adaptive: dt <= force sqrt(h / max |a|)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.force = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.force; }});
  add({.path = "time.dt_min",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.0,
       .lower = at_least(0),
       .unit = "s",
       .description = "floor of the time step: a step below it stops the run as a numerical "
                      "failure (0: no floor)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.time.dt_min = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.time.dt_min; }});

  // ---- [[body]]: shape first, it decides which keys below apply.
  add({.path = "body.shape",
       .type = T::kString,
       .presence = P::kRequired,
       .choices = {"circle", "ellipse", "rectangle", "sphere", "ellipsoid", "box"},
       .description = "body shape (circle/ellipse/rectangle in 2D, sphere/ellipsoid/box in 3D)",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].shape = as_string(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].shape; }});
  add({.path = "body.center",
       .type = T::kFloatVector,
       .presence = P::kRequired,
       .unit = "m",
       .description = "centre of the body (the lattice is anchored here)",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].center = as_floats(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].center; }});
  add({.path = "body.radius",
       .type = T::kFloat,
       .presence = P::kShapeSpecific,
       .lower = above(0),
       .shapes = {"circle", "sphere"},
       .unit = "m",
       .description = "radius",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].radius = as_float(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].radius; }});
  add({.path = "body.semi_axes",
       .type = T::kFloatVector,
       .presence = P::kShapeSpecific,
       .lower = above(0),
       .shapes = {"ellipse", "ellipsoid"},
       .unit = "m",
       .description = "semi-axes along x, y (, z)",
       .set = [](Case& c, std::size_t b,
                 const KeyValue& v) { c.bodies[b].semi_axes = as_floats(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].semi_axes; }});
  add({.path = "body.size",
       .type = T::kFloatVector,
       .presence = P::kShapeSpecific,
       .lower = above(0),
       .shapes = {"rectangle", "box"},
       .unit = "m",
       .description = "full side lengths along x, y (, z)",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].size = as_floats(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].size; }});
  add({.path = "body.velocity",
       .type = T::kFloatVector,
       .presence = P::kDefault,
       .default_value = std::vector<double>{},
       .unit = "m/s",
       .description = "initial velocity of the centre",
       .set = [](Case& c, std::size_t b,
                 const KeyValue& v) { c.bodies[b].velocity = as_floats(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].velocity; }});
  add({.path = "body.angular_velocity",
       .type = T::kRotation,
       .presence = P::kDefault,
       .default_value = std::vector<double>{},
       .unit = "rad/s",
       .description = "initial rigid rotation about the centre (a number in 2D, a 3-vector in 3D)",
       .set = [](Case& c, std::size_t b,
                 const KeyValue& v) { c.bodies[b].angular_velocity = as_floats(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue {
         return c.bodies[b].angular_velocity;
       }});
  add({.path = "body.strain_rate",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.0,
       .unit = "1/s",
       .description = "initial pure straining motion about the centre, v = s (x, -y) in 2D and "
                      "s (x, -y/2, -z/2) in 3D (divergence-free; starts a mode-2 oscillation "
                      "from a round drop)",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].strain_rate = as_float(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].strain_rate; }});
  add({.path = "body.fill",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string(BodySpec{}.fill),
       .choices = {"relaxed", "packed", "lattice"},
       .description =
           "initial particles: relaxed (curved shapes: concentric rings / shells stretched onto "
           "the shape), packed (curved shapes: the lattice packed by particle shifting with the "
           "outer layer held to the shape), both with rectangles and boxes on the lattice and "
           "masses solved for a uniform summation density (body_fitted.hpp, fill.hpp); or lattice "
           "(the paper's: centre + (k + 0 or 1/2) dx per axis, equal masses rho0 dx^dim); the "
           "method's is packed in 2D and relaxed in 3D (docs/method.md)",
       .set = [](Case& c, std::size_t b, const KeyValue& v) { c.bodies[b].fill = as_string(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].fill; }});
  add({.path = "body.initial_pressure",
       .type = T::kString,
       .presence = P::kDefault,
       .default_value = std::string("laplace"),
       .choices = {"laplace", "zero"},
       .description =
           "relaxed fill: the uniform initial pressure, laplace (sigma (dim - 1) / R of the "
           "circle / sphere of the same volume, so the drop starts near its equilibrium "
           "compression) or zero (density rho0)",
       .set = [](Case& c, std::size_t b,
                 const KeyValue& v) { c.bodies[b].initial_pressure = as_string(v); },
       .get = [](const Case& c, std::size_t b) -> KeyValue { return c.bodies[b].initial_pressure; }});

  // ---- [domain]
  add({.path = "domain.box_min",
       .type = T::kFloatVector,
       .presence = P::kDefault,
       .default_value = std::vector<double>{},
       .unit = "m",
       .description = "lower corner of the box the particles must stay in: a particle leaving "
                      "it stops the run as a numerical failure (with box_max; both zero: no box)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.domain.box_min = as_floats(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.domain.box_min; }});
  add({.path = "domain.box_max",
       .type = T::kFloatVector,
       .presence = P::kDefault,
       .default_value = std::vector<double>{},
       .unit = "m",
       .description = "upper corner of that box (with box_min; both zero: no box)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.domain.box_max = as_floats(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.domain.box_max; }});

  // ---- [output]
  add({.path = "output.every",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 1.0e-4,
       .lower = above(0),
       .unit = "s",
       .description = "simulated time between output frames",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.output.every = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.output.every; }});
  add({.path = "output.formats",
       .type = T::kStringArray,
       .presence = P::kDefault,
       .default_value = std::vector<std::string>{"vtu", "png"},
       .choices = {"vtu", "png", "csv"},
       .description = "frame formats to write (may be empty)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.output.formats = as_strings(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.output.formats; }});
  add({.path = "output.diagnostics_every",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = std::int64_t{1},
       .lower = at_least(1),
       .unit = "steps",
       .description = "interval between diagnostics.csv rows",
       .set =
           [](Case& c, std::size_t, const KeyValue& v) {
             c.output.diagnostics_every = static_cast<int>(as_integer(v));
           },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return static_cast<std::int64_t>(c.output.diagnostics_every);
       }});
  add({.path = "output.checkpoint_every",
       .type = T::kFloat,
       .presence = P::kDefault,
       .default_value = 0.0,
       .lower = at_least(0),
       .unit = "s",
       .description = "simulated time between checkpoints in DIR/checkpoints, from which `meniscus "
                      "run --resume DIR` continues (0: none; a signal or a numerical failure "
                      "still writes one)",
       .set = [](Case& c, std::size_t, const KeyValue& v) { c.output.checkpoint_every = as_float(v); },
       .get = [](const Case& c, std::size_t) -> KeyValue { return c.output.checkpoint_every; }});
  add({.path = "output.checkpoint_keep",
       .type = T::kInteger,
       .presence = P::kDefault,
       .default_value = std::int64_t{3},
       .lower = at_least(1),
       .upper = at_most(1000),
       .description = "checkpoints kept; older ones are deleted once a newer one is on disk",
       .set =
           [](Case& c, std::size_t, const KeyValue& v) {
             c.output.checkpoint_keep = static_cast<int>(as_integer(v));
           },
       .get = [](const Case& c, std::size_t) -> KeyValue {
         return static_cast<std::int64_t>(c.output.checkpoint_keep);
       }});
  return s;
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

// Built by appending: "[" + join(...) trips a GCC 12 -Wrestrict false positive.
std::string bracketed(const std::vector<std::string>& items) {
  std::string out = "[";
  out += join(items, ", ");
  out += ']';
  return out;
}

// Shortest text that reads back to the same double, exponent without leading zeros ("2e-4",
// not "2e-04"; both are valid TOML).
std::string shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  const auto e = text.find('e');
  if (e != std::string::npos) {
    std::size_t digits = e + 1;
    if (digits < text.size() && (text[digits] == '-' || text[digits] == '+')) ++digits;
    if (text[digits - 1] == '+') text.erase(--digits, 1);
    while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
  }
  return text;
}

}  // namespace

std::string_view KeySpec::table() const {
  const auto dot = path.find('.');
  return dot == std::string::npos ? std::string_view{} : std::string_view(path).substr(0, dot);
}

std::string_view KeySpec::name() const {
  const auto dot = path.find('.');
  return dot == std::string::npos ? std::string_view(path) : std::string_view(path).substr(dot + 1);
}

bool KeySpec::applies_to(std::string_view shape) const {
  if (presence != Presence::kShapeSpecific) return true;
  return std::find(shapes.begin(), shapes.end(), shape) != shapes.end();
}

const std::vector<KeySpec>& case_schema() {
  // Built once, never modified: a constant table, not state.
  static const std::vector<KeySpec> schema = build_schema();
  return schema;
}

const KeySpec* find_key_spec(std::string_view path) {
  for (const auto& spec : case_schema()) {
    if (spec.path == path) return &spec;
  }
  return nullptr;
}

const std::vector<std::string>& case_tables() {
  static const std::vector<std::string> tables = {"fluid", "discretization", "surface", "relax", "time",
                                                  "body", "domain", "output"};
  return tables;
}

int shape_dimension(std::string_view shape) {
  if (shape == "circle" || shape == "ellipse" || shape == "rectangle") return 2;
  if (shape == "sphere" || shape == "ellipsoid" || shape == "box") return 3;
  return 0;
}

std::string describe_type(const KeySpec& spec, int dimension) {
  switch (spec.type) {
    case KeyType::kFloat:
      return "a number";
    case KeyType::kInteger:
      return "an integer";
    case KeyType::kString:
      return "a string";
    case KeyType::kFloatVector:
      return dimension == 2 || dimension == 3 ? fmt::format("{} numbers", dimension)
                                              : "a vector of `dimension` numbers";
    case KeyType::kRotation:
      if (dimension == 2) return "a number (rotation about z)";
      if (dimension == 3) return "3 numbers";
      return "a number in 2D, 3 numbers in 3D";
    case KeyType::kStringArray:
      return "an array of strings";
  }
  return "?";
}

std::string describe_bounds(const KeySpec& spec) {
  if (spec.lower && spec.upper) {
    return fmt::format("in {}{}, {}{}", spec.lower->inclusive ? '[' : '(',
                       shortest(spec.lower->value), shortest(spec.upper->value),
                       spec.upper->inclusive ? ']' : ')');
  }
  if (spec.lower) {
    return fmt::format("{} {}", spec.lower->inclusive ? ">=" : ">", shortest(spec.lower->value));
  }
  if (spec.upper) {
    return fmt::format("{} {}", spec.upper->inclusive ? "<=" : "<", shortest(spec.upper->value));
  }
  return "";
}

std::string describe_choices(const KeySpec& spec) {
  if (spec.choices.empty()) return "";
  if (spec.choices.size() == 1) return spec.choices[0];
  if (spec.choices.size() == 2) return spec.choices[0] + " or " + spec.choices[1];
  return "one of " + join(spec.choices, ", ");
}

std::string describe_constraint(const KeySpec& spec) {
  const bool per_element = spec.type == KeyType::kFloatVector || spec.type == KeyType::kRotation ||
                           spec.type == KeyType::kStringArray;
  std::string text = spec.choices.empty() ? describe_bounds(spec) : describe_choices(spec);
  if (spec.choices.size() == 1) text = "only " + text;
  return per_element && !text.empty() ? "each " + text : text;
}

std::string describe_presence(const KeySpec& spec) {
  switch (spec.presence) {
    case Presence::kRequired:
      return "required";
    case Presence::kShapeSpecific:
      return "required for " + join(spec.shapes, ", ") + ", forbidden otherwise";
    case Presence::kDefault:
      if (const auto* v = std::get_if<std::vector<double>>(&spec.default_value); v && v->empty()) {
        return "default zeros";
      }
      return "default " + toml_value_text(spec, spec.default_value, 3);
  }
  return "";
}

std::string toml_float_text(double value) {
  std::string text = shortest(value);
  // TOML reads "1" as an integer; keep floats floats on the way back.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string toml_string_text(std::string_view value) {
  std::string out = "\"";
  for (const char ch : value) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          out += fmt::format("\\u{:04X}", u);
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  return out;
}

std::string toml_value_text(const KeySpec& spec, const KeyValue& value, int dimension) {
  if (const auto* d = std::get_if<double>(&value)) return toml_float_text(*d);
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&value)) return toml_string_text(*s);
  if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    if (spec.type == KeyType::kRotation && dimension == 2 && v->size() == 1) {
      return toml_float_text((*v)[0]);
    }
    std::vector<std::string> items;
    for (const double x : *v) items.push_back(toml_float_text(x));
    return bracketed(items);
  }
  const auto& strings = std::get<std::vector<std::string>>(value);
  std::vector<std::string> items;
  for (const auto& s : strings) items.push_back(toml_string_text(s));
  return bracketed(items);
}

std::string describe_schema() {
  std::string out;
  for (const auto& spec : case_schema()) {
    const std::string key = spec.is_body_key() ? "body[i]." + std::string(spec.name()) : spec.path;
    const std::string constraint = describe_constraint(spec);
    out += fmt::format("{}: {}; {}{}{}\n    {}\n", key, describe_type(spec, 0),
                       describe_presence(spec), constraint.empty() ? "" : "; " + constraint,
                       spec.unit.empty() ? "" : "; " + spec.unit, spec.description);
  }
  return out;
}

}  // namespace meniscus
