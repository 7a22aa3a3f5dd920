#include "meniscus/setup/fill.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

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

void check_particle_budget(const Case& c) {
  const double n = estimate_particle_count(c);
  if (!(n <= kMaxParticles)) {
    const double bytes = n * (c.dimension == 2 ? kBytesPerParticle2d : kBytesPerParticle3d);
    throw CaseError(
        c.source, "discretization.spacing",
        fmt::format("the bodies would need about {:.3g} particles at spacing {} m, about {:.3g} GB "
                    "of memory (~{} B per particle in {}D); the limit is {:.0f} million: use a "
                    "larger spacing or smaller bodies",
                    n, c.discretization.spacing, bytes / 1e9,
                    c.dimension == 2 ? kBytesPerParticle2d : kBytesPerParticle3d, c.dimension,
                    kMaxParticles / 1e6));
  }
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
std::size_t count_lattice_points(const Shape<Dim>& shape, double dx) {
  std::size_t n = 0;
  for_each_lattice_point(shape, dx, shape_range(shape, dx), [&](const Vec<Dim>&) {
    ++n;
    return true;
  });
  return n;
}

template <int Dim>
ParticleStore<Dim> fill_bodies(const Case& c) {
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
  for (std::size_t b = 0; b < shapes.size(); ++b) {
    const Vec<Dim> v0 = vec_of<Dim>(c.bodies[b].velocity);
    const auto& omega = c.bodies[b].angular_velocity;
    const auto body_index = static_cast<std::int32_t>(b);
    for_each_lattice_point(shapes[b], dx, shape_range(shapes[b], dx), [&](const Vec<Dim>& d) {
      store.add(shapes[b].center() + d, v0 + rotation_velocity<Dim>(omega, d), mass, rho0,
                body_index);
      return true;
    });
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

template ParticleStore<2> fill_bodies<2>(const Case&);
template ParticleStore<3> fill_bodies<3>(const Case&);
template Vec<2> lattice_phase<2>(const Shape<2>&, double);
template Vec<3> lattice_phase<3>(const Shape<3>&, double);
template std::size_t count_lattice_points<2>(const Shape<2>&, double);
template std::size_t count_lattice_points<3>(const Shape<3>&, double);

}  // namespace meniscus
