#include "meniscus/sim/relax.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "meniscus/integration/time_step.hpp"
#include "meniscus/setup/shapes.hpp"
#include "meniscus/sim/simulation.hpp"

namespace meniscus {

bool relaxes_body(const Case& c, std::size_t b) {
  if (!(c.fluid.surface_tension > 0.0) || c.surface.model == "none" ||
      !(c.relax.capillary_times > 0.0)) {
    return false;
  }
  const BodySpec& body = c.bodies.at(b);
  const double dx = c.discretization.spacing;
  const ShapeKind kind = c.dimension == 2 ? Shape<2>::from_body(body, dx).kind()
                                          : Shape<3>::from_body(body, dx).kind();
  return body.fill != "lattice" && kind == ShapeKind::kEllipsoid;
}

namespace {

// The equal-volume radius of the largest relaxed body (0 where none relaxes): its capillary
// time sets the relaxation's length and its capillary speed the tolerance.
double largest_relaxed_radius(const Case& c) {
  double largest = 0.0;
  const double dx = c.discretization.spacing;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    if (!relaxes_body(c, b)) continue;
    largest = std::max(largest, c.dimension == 2
                                    ? Shape<2>::from_body(c.bodies[b], dx).equivalent_radius()
                                    : Shape<3>::from_body(c.bodies[b], dx).equivalent_radius());
  }
  return largest;
}

}  // namespace

double relaxation_time(const Case& c) {
  const double r = largest_relaxed_radius(c);
  if (r == 0.0) return 0.0;
  return c.relax.capillary_times * std::sqrt(c.fluid.density * r * r * r / c.fluid.surface_tension);
}

long relaxation_steps(const Case& c) {
  return static_cast<long>(std::ceil(relaxation_time(c) / time_step_limits(c).dt()));
}

double relaxation_speed_tolerance(const Case& c) {
  const double r = largest_relaxed_radius(c);
  if (r == 0.0) return 0.0;
  return c.relax.tolerance * std::sqrt(c.fluid.surface_tension / (c.fluid.density * r));
}

template <int Dim>
RelaxReport relax_bodies(const Case& c, ParticleStore<Dim>& store) {
  RelaxReport report;
  const double dx = c.discretization.spacing;
  // Which bodies relax, and the stretch from their sphere onto their shape.
  std::vector<char> relaxes(c.bodies.size(), 0);
  std::vector<Vec<Dim>> center(c.bodies.size()), stretch(c.bodies.size());
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    if (!relaxes_body(c, b)) continue;
    const Shape<Dim> shape = Shape<Dim>::from_body(c.bodies[b], dx);
    relaxes[b] = 1;
    center[b] = shape.center();
    const Vec<Dim> semi = shape.half_extent();
    stretch[b] = semi / std::pow(semi.prod(), 1.0 / Dim);
  }
  ParticleStore<Dim> sphere;
  std::vector<std::size_t> origin;  // index in `store` of each relaxed particle
  for (std::size_t i = 0; i < store.owned; ++i) {
    const auto b = static_cast<std::size_t>(store.body[i]);
    if (!relaxes[b]) continue;
    origin.push_back(i);
    const Vec<Dim> x = center[b] + (store.position[i] - center[b]).cwiseQuotient(stretch[b]);
    sphere.add(x, Vec<Dim>::Zero(), store.mass[i], store.density[i], store.body[i]);
  }
  if (origin.empty()) return report;

  Case rc = c;
  rc.time.max_steps = 0;
  Simulation<Dim> sim(rc, std::move(sphere));
  const double keep = 1.0 - c.relax.damping;
  report.ran = true;
  const double duration = relaxation_time(c);
  const double tolerance = relaxation_speed_tolerance(c);
  report.tolerance = tolerance;
  // Rest is judged only once the damped velocities have answered the forces: under a steady
  // force, v_n = v_terminal (1 - keep^n), 95 % of it after ln 20 / -ln(keep) steps (148 at
  // damping 0.02). Before that a fill that starts at rest looks at rest whatever its forces.
  const long settle_steps = static_cast<long>(std::ceil(std::log(20.0) / -std::log(keep)));
  for (long s = 0; sim.time() < duration * (1.0 - 1e-12); ++s) {
    sim.step();
    auto& p = sim.particles();
    double vmax2 = 0.0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      p.velocity[i] *= keep;
      vmax2 = std::max(vmax2, p.velocity[i].squaredNorm());
    }
    report.steps = s + 1;
    report.final_max_speed = std::sqrt(vmax2);
    if (s == 0) report.initial_max_speed = report.final_max_speed;
    if (s + 1 >= settle_steps && report.final_max_speed < tolerance) {
      report.at_rest = true;
      break;
    }
  }
  report.simulated_time = sim.time();
  // Back onto the shapes. The simulation reordered its particles; ids say where each came from.
  const ParticleStore<Dim>& p = sim.particles();
  report.min_density = *std::min_element(p.density.begin(), p.density.begin() + p.owned);
  report.max_density = *std::max_element(p.density.begin(), p.density.begin() + p.owned);
  for (std::size_t k = 0; k < p.owned; ++k) {
    const std::size_t i = origin[static_cast<std::size_t>(p.id[k])];
    const auto b = static_cast<std::size_t>(store.body[i]);
    const Vec<Dim> offset = (p.position[k] - center[b]).cwiseProduct(stretch[b]);
    // Velocities stay the fill's rigid motion: particles move a small fraction of dx here.
    store.position[i] = center[b] + offset;
    store.density[i] = p.density[k];
  }
  return report;
}

template RelaxReport relax_bodies<2>(const Case&, ParticleStore<2>&);
template RelaxReport relax_bodies<3>(const Case&, ParticleStore<3>&);

}  // namespace meniscus
