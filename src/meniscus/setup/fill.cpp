#include "meniscus/setup/fill.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/density.hpp"
#include "meniscus/setup/body_fitted.hpp"
#include "meniscus/setup/particle_budget.hpp"
#include "meniscus/setup/rest_masses.hpp"

namespace meniscus {
namespace {

// Lattice indices [first, last] per axis; point k sits at centre + (k + phase) dx.
template <int Dim>
struct LatticeRange {
  Vec<Dim> phase;
  std::array<std::int64_t, Dim> first;
  std::array<std::int64_t, Dim> last;
  bool empty() const {
    for (int a = 0; a < Dim; ++a) {
      if (first[a] > last[a]) return true;
    }
    return false;
  }
};

// The lattice indices that can fall inside the shape.
template <int Dim>
LatticeRange<Dim> shape_range(const Shape<Dim>& shape, double dx) {
  LatticeRange<Dim> r;
  r.phase = lattice_phase(shape, dx);
  for (int a = 0; a < Dim; ++a) {
    const double e = shape.half_extent()[a] / dx;
    r.first[a] = static_cast<std::int64_t>(std::floor(-e - r.phase[a]));
    r.last[a] = static_cast<std::int64_t>(std::ceil(e - r.phase[a]));
  }
  return r;
}

// Narrows `r` to the lattice points of `shape` within the box [lo, hi] (absolute coordinates).
template <int Dim>
LatticeRange<Dim> clip_range(LatticeRange<Dim> r, const Shape<Dim>& shape, double dx,
                             const Vec<Dim>& lo, const Vec<Dim>& hi) {
  for (int a = 0; a < Dim; ++a) {
    const double c = shape.center()[a];
    const auto k_lo = static_cast<std::int64_t>(std::floor((lo[a] - c) / dx - r.phase[a]));
    const auto k_hi = static_cast<std::int64_t>(std::ceil((hi[a] - c) / dx - r.phase[a]));
    r.first[a] = std::max(r.first[a], k_lo);
    r.last[a] = std::min(r.last[a], k_hi);
  }
  return r;
}

// Calls visit(offset) for each lattice point of `range` inside the shape, x fastest; stops
// early when visit returns false. Returns false when stopped.
template <int Dim, class Visit>
bool for_each_lattice_point(const Shape<Dim>& shape, double dx, const LatticeRange<Dim>& range,
                            Visit&& visit) {
  if (range.empty()) return true;
  std::array<std::int64_t, Dim> k = range.first;
  while (true) {
    // (k + phase) is exact (small integers and halves), so mirror points get exactly negated
    // offsets and the fill is symmetric about the centre to the last bit.
    Vec<Dim> d;
    for (int a = 0; a < Dim; ++a) d[a] = (static_cast<double>(k[a]) + range.phase[a]) * dx;
    if (shape.contains_offset(d) && !visit(d)) return false;
    int a = 0;
    while (a < Dim && k[a] == range.last[a]) {
      k[a] = range.first[a];
      ++a;
    }
    if (a == Dim) return true;
    ++k[a];
  }
}

template <int Dim>
Vec<Dim> vec_of(const std::vector<double>& values) {
  Vec<Dim> v = Vec<Dim>::Zero();
  for (int a = 0; a < Dim && a < static_cast<int>(values.size()); ++a) v[a] = values[a];
  return v;
}

// Rigid rotation velocity omega x r (omega a scalar about z in 2D).
template <int Dim>
Vec<Dim> rotation_velocity(const std::vector<double>& omega, const Vec<Dim>& r) {
  if constexpr (Dim == 2) {
    const double w = omega.empty() ? 0.0 : omega[0];
    return Vec<2>(-w * r.y(), w * r.x());
  } else {
    return vec_of<3>(omega).cross(r);
  }
}

std::string vector_text(const std::vector<double>& v) {
  return fmt::format("[{}]", fmt::join(v, ", "));
}

template <int Dim>
std::string point_text(const Vec<Dim>& x) {
  return fmt::format("({})", fmt::join(x.data(), x.data() + Dim, ", "));
}

// Why a body has no lattice point: its extent does not reach the lattice points nearest its
// centre.
template <int Dim>
std::string no_particles_reason(const BodySpec& body, const Shape<Dim>& shape, double dx) {
  const Vec<Dim> nearest = lattice_phase(shape, dx) * dx;
  const std::string where = fmt::format(
      "the lattice points nearest the centre are {:.4g} m from it (offset {} m at spacing {} m)",
      nearest.norm(), point_text<Dim>(nearest), dx);
  if (body.shape == "circle" || body.shape == "sphere") {
    return fmt::format("shape yields no particles: radius {} m is too small: {}", body.radius,
                       where);
  }
  if (body.shape == "ellipse" || body.shape == "ellipsoid") {
    return fmt::format("shape yields no particles: semi_axes {} m are too small: {}",
                       vector_text(body.semi_axes), where);
  }
  return fmt::format("shape yields no particles: size {} m is too small: {}",
                     vector_text(body.size), where);
}

template <int Dim>
std::vector<Shape<Dim>> body_shapes(const Case& c) {
  std::vector<Shape<Dim>> shapes;
  for (const auto& body : c.bodies) {
    shapes.push_back(Shape<Dim>::from_body(body, c.discretization.spacing));
  }
  return shapes;
}

bool boxes_intersect(const auto& a, const auto& b) {
  return (a.lower().array() < b.upper().array()).all() &&
         (b.lower().array() < a.upper().array()).all();
}

// The first lattice point of `from` inside `into`, if any.
template <int Dim>
std::optional<Vec<Dim>> first_point_inside(const Shape<Dim>& from, const Shape<Dim>& into,
                                           double dx) {
  const auto range = clip_range(shape_range(from, dx), from, dx, into.lower(), into.upper());
  std::optional<Vec<Dim>> found;
  for_each_lattice_point(from, dx, range, [&](const Vec<Dim>& d) {
    const Vec<Dim> x = from.center() + d;
    if (into.contains(x)) {
      found = x;
      return false;
    }
    return true;
  });
  return found;
}

// Shapes are convex, axis-aligned and centred on the lattice anchor, so membership only gets
// harder as |d| grows along any axis: the shape has a lattice point exactly when the points
// nearest its centre (offset phase dx) are inside. O(1), whatever the body's extent.
template <int Dim>
bool has_lattice_points(const Shape<Dim>& shape, double dx) {
  return shape.contains_offset(lattice_phase(shape, dx) * dx);
}

template <int Dim>
void validate_geometry_dim(const Case& c) {
  const double dx = c.discretization.spacing;
  const auto shapes = body_shapes<Dim>(c);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (!has_lattice_points(shapes[i], dx)) {
      throw CaseError(c.source, fmt::format("body[{}]", i),
                      no_particles_reason<Dim>(c.bodies[i], shapes[i], dx));
    }
  }
  // Checked only now: with every body at least dx/2 thick on every axis, the estimate bounds the
  // lattice ranges walked below.
  check_particle_budget(c);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    for (std::size_t j = i + 1; j < shapes.size(); ++j) {
      if (!boxes_intersect(shapes[i], shapes[j])) continue;
      // A point of body a inside body b: reported on b, the body it intrudes into.
      for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        if (const auto x = first_point_inside(shapes[a], shapes[b], dx)) {
          throw CaseError(c.source, fmt::format("body[{}]", b),
                          fmt::format("overlaps body[{0}] (body[{0}]'s lattice point {1} m "
                                      "lies inside body[{2}])",
                                      a, point_text<Dim>(*x), b));
        }
      }
    }
  }
}

// Laplace pressure of the circle / sphere with the body's area / volume: the pressure a drop of
// that size holds at equilibrium, sigma (dim - 1) / R.
template <int Dim>
double laplace_pressure(const Case& c, const Shape<Dim>& shape) {
  return c.fluid.surface_tension * (Dim - 1) / shape.equivalent_radius();
}

// Masses of relaxed bodies solved so that the summation density (Eq 1) is uniform: rho0, or
// rho0 + p_L / c^2 with initial_pressure = "laplace", so that the drop does not first have to
// compress itself to hold its Laplace pressure (an acoustic jolt of order p_L / (rho c)).
template <int Dim>
void quiet_start(const Case& c, const std::vector<Shape<Dim>>& shapes,
                 const std::vector<std::size_t>& first, ParticleStore<Dim>& store,
                 FillReport* report) {
  const double rho0 = c.fluid.density;
  const double c2 = c.fluid.sound_speed * c.fluid.sound_speed;
  const bool tension = c.fluid.surface_tension > 0.0 && c.surface.model != "none";
  std::vector<double> target(store.size(), rho0);
  std::vector<std::uint8_t> adjustable(store.size(), 0);
  bool any = false;
  for (std::size_t b = 0; b < shapes.size(); ++b) {
    if (c.bodies[b].fill == "lattice") continue;
    any = true;
    // The pressure inside at equilibrium: the Laplace pressure.
    const double p =
        tension && c.bodies[b].initial_pressure == "laplace" ? laplace_pressure(c, shapes[b]) : 0.0;
    for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
      target[i] = rho0 + p / c2;
      adjustable[i] = 1;
    }
  }
  // The packing's own density error, for the report: equal masses, particles whose kernel
  // support lies inside the body (the outer layers are short of neighbours by construction).
  const double h = c.smoothing_length();
  std::vector<double> packing;
  if (report) {
    packing.resize(store.size());
    const CubicSpline<Dim> kernel(h);
    CellList<Dim> cells;
    cells.build(store.position, store.owned, kernel.support_radius());
    std::vector<std::uint8_t> flags(store.size(), 0);
    std::swap(flags, store.surface);
    DensityWorkspace work;
    summation_density(store, cells, kernel, packing, work);
    std::swap(flags, store.surface);
  }
  RestMassesResult solved;
  if (any && c.discretization.density == "continuity") {
    // The continuity density starts from whatever density it is given: equal masses carrying
    // the body's volume, at the target density, are a quiet start without a mass solve.
    for (std::size_t b = 0; b < shapes.size(); ++b) {
      if (c.bodies[b].fill == "lattice") continue;
      const double n = static_cast<double>(first[b + 1] - first[b]);
      for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
        store.mass[i] = target[i] * shapes[b].volume() / n;
        store.density[i] = target[i];
      }
    }
  } else if (any) {
    solved = set_target_masses(store, h, target, adjustable);
  }
  if (!report) return;
  report->bodies.clear();
  for (std::size_t b = 0; b < shapes.size(); ++b) {
    BodyFillReport r;
    r.layout = shapes[b].kind() != ShapeKind::kEllipsoid ? "lattice"
               : c.bodies[b].fill == "packed"           ? (c.relax.packing_rings > 0 ? "layers+packed" : "packed")
               : c.bodies[b].fill == "relaxed"          ? "layers"
                                                        : "lattice";
    r.particles = first[b + 1] - first[b];
    r.target_density = target[first[b]];
    const Shape<Dim> inner(shapes[b].kind(), shapes[b].center(),
                           (shapes[b].half_extent().array() - 2.0 * h).max(0.0).matrix(), 0.0);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
      const double m = store.mass[i] / (rho0 * std::pow(c.discretization.spacing, Dim));
      r.min_mass = std::min(r.min_mass, m);
      r.max_mass = std::max(r.max_mass, m);
      r.max_density_error = std::max(r.max_density_error, std::abs(store.density[i] / target[i] - 1.0));
      if (inner.contains(store.position[i])) {
        lo = std::min(lo, packing[i] / rho0 - 1.0);
        hi = std::max(hi, packing[i] / rho0 - 1.0);
      }
    }
    r.packing_error_min = std::isfinite(lo) ? lo : 0.0;
    r.packing_error_max = std::isfinite(hi) ? hi : 0.0;
    r.mass_iterations = c.bodies[b].fill != "lattice" ? solved.iterations : 0;
    report->bodies.push_back(r);
  }
}

}  // namespace

template <int Dim>
Vec<Dim> lattice_phase(const Shape<Dim>& shape, double dx) {
  Vec<Dim> phase;
  for (int a = 0; a < Dim; ++a) {
    const long n = std::lround(2.0 * shape.half_extent()[a] / dx);
    phase[a] = n % 2 == 0 ? 0.5 : 0.0;
  }
  return phase;
}

template <int Dim>
std::vector<Vec<Dim>> lattice_offsets(const Shape<Dim>& shape, double dx) {
  std::vector<Vec<Dim>> points;
  for_each_lattice_point(shape, dx, shape_range(shape, dx), [&](const Vec<Dim>& d) {
    points.push_back(d);
    return true;
  });
  return points;
}

template <int Dim>
std::size_t count_lattice_points(const Shape<Dim>& shape, double dx) {
  std::size_t n = 0;
  for_each_lattice_point(shape, dx, shape_range(shape, dx), [&](const Vec<Dim>&) {
    ++n;
    return true;
  });
  return n;
}

template <int Dim>
ParticleStore<Dim> fill_bodies(const Case& c, FillReport* report) {
  if (c.dimension != Dim) {
    throw CaseError(
        c.source, "dimension",
        fmt::format("fill_bodies<{}> called on a case of dimension {}", Dim, c.dimension));
  }
  const double dx = c.discretization.spacing;
  const double rho0 = c.fluid.density;
  const double mass = rho0 * std::pow(dx, Dim);
  const auto shapes = body_shapes<Dim>(c);
  ParticleStore<Dim> store;
  std::vector<std::size_t> first(shapes.size() + 1, 0);
  std::vector<PackingReport> packings(shapes.size());
  for (std::size_t b = 0; b < shapes.size(); ++b) {
    const Vec<Dim> v0 = vec_of<Dim>(c.bodies[b].velocity);
    const auto& omega = c.bodies[b].angular_velocity;
    const auto body_index = static_cast<std::int32_t>(b);
    const double s = c.bodies[b].strain_rate;
    auto add = [&](const Vec<Dim>& d) {
      Vec<Dim> strain = -0.5 * s * d;
      if constexpr (Dim == 2) strain.y() = -s * d.y();
      strain.x() = s * d.x();
      store.add(shapes[b].center() + d, v0 + rotation_velocity<Dim>(omega, d) + strain, mass,
                rho0, body_index);
      return true;
    };
    first[b] = store.size();
    if (c.bodies[b].fill == "relaxed" && shapes[b].kind() == ShapeKind::kEllipsoid) {
      for (const Vec<Dim>& d : layered_points(shapes[b], dx)) add(d);
    } else if (c.bodies[b].fill == "packed" && shapes[b].kind() == ShapeKind::kEllipsoid) {
      PackingReport packing;
      const int sweeps = static_cast<int>(c.relax.packing_sweeps);
      const int rings = static_cast<int>(c.relax.packing_rings);
      for (const Vec<Dim>& d : rings > 0 ? ringed_packing(shapes[b], dx, rings, sweeps, &packing)
                                         : relaxed_packing(shapes[b], dx, sweeps, &packing)) {
        add(d);
      }
      packings[b] = packing;
    } else {
      for_each_lattice_point(shapes[b], dx, shape_range(shapes[b], dx), add);
    }
  }
  first[shapes.size()] = store.size();
  quiet_start(c, shapes, first, store, report);
  if (report) {
    for (std::size_t b = 0; b < shapes.size(); ++b) {
      report->bodies[b].packing_sweeps = packings[b].sweeps;
      report->bodies[b].packing_last_shift = packings[b].last_max_shift;
    }
  }
  return store;
}

double estimate_particle_count(const Case& c) {
  const double dx = c.discretization.spacing;
  double n = 0.0;
  if (c.dimension == 2) {
    for (const auto& s : body_shapes<2>(c)) n += s.volume() / (dx * dx);
  } else {
    for (const auto& s : body_shapes<3>(c)) n += s.volume() / (dx * dx * dx);
  }
  return n;
}

void validate_geometry(const Case& c) {
  if (c.dimension == 2) {
    validate_geometry_dim<2>(c);
  } else if (c.dimension == 3) {
    validate_geometry_dim<3>(c);
  } else {
    throw CaseError(c.source, "dimension", fmt::format("must be 2 or 3 (got {})", c.dimension));
  }
}

template ParticleStore<2> fill_bodies<2>(const Case&, FillReport*);
template ParticleStore<3> fill_bodies<3>(const Case&, FillReport*);
template Vec<2> lattice_phase<2>(const Shape<2>&, double);
template Vec<3> lattice_phase<3>(const Shape<3>&, double);
template std::size_t count_lattice_points<2>(const Shape<2>&, double);
template std::size_t count_lattice_points<3>(const Shape<3>&, double);
template std::vector<Vec<2>> lattice_offsets<2>(const Shape<2>&, double);
template std::vector<Vec<3>> lattice_offsets<3>(const Shape<3>&, double);

}  // namespace meniscus
