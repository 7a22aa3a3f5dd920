#include "meniscus/setup/shapes.hpp"

#include <fmt/format.h>

#include <numbers>
#include <stdexcept>

#include "meniscus/case/case_schema.hpp"

namespace meniscus {
namespace {

template <int Dim>
Vec<Dim> to_vec(const std::vector<double>& values, const char* what) {
  if (values.size() != static_cast<std::size_t>(Dim)) {
    throw std::invalid_argument(
        fmt::format("Shape<{}>: body {} has {} components", Dim, what, values.size()));
  }
  Vec<Dim> v;
  for (int a = 0; a < Dim; ++a) v[a] = values[a];
  return v;
}

}  // namespace

template <int Dim>
Shape<Dim>::Shape(ShapeKind kind, const V& center, const V& half_extent, double tolerance)
    : kind_(kind),
      center_(center),
      half_extent_(half_extent),
      tolerance_(tolerance),
      ellipsoid_threshold_(1.0 - tolerance / half_extent.maxCoeff()) {}

template <int Dim>
Shape<Dim> Shape<Dim>::from_body(const BodySpec& body, double spacing) {
  if (shape_dimension(body.shape) != Dim) {
    throw std::invalid_argument(
        fmt::format("Shape<{}>: shape \"{}\" is not a {}D shape", Dim, body.shape, Dim));
  }
  const V center = to_vec<Dim>(body.center, "center");
  const double tolerance = kTolerance * spacing;
  if (body.shape == "circle" || body.shape == "sphere") {
    return Shape(ShapeKind::kEllipsoid, center, V::Constant(body.radius), tolerance);
  }
  if (body.shape == "ellipse" || body.shape == "ellipsoid") {
    return Shape(ShapeKind::kEllipsoid, center, to_vec<Dim>(body.semi_axes, "semi_axes"),
                 tolerance);
  }
  return Shape(ShapeKind::kBox, center, 0.5 * to_vec<Dim>(body.size, "size"), tolerance);
}

template <int Dim>
bool Shape<Dim>::contains_offset(const V& d) const {
  if (kind_ == ShapeKind::kBox) {
    return ((d.array().abs() + tolerance_) < half_extent_.array()).all();
  }
  // Normalised radius s: s = 1 on the surface. Near the surface, s = 1 - t / a moves the point
  // by t along the radius when a is the semi-axis in that direction; dividing by the largest
  // semi-axis keeps the margin at most `tolerance` in every direction.
  const double s2 = (d.array() / half_extent_.array()).square().sum();
  return s2 < ellipsoid_threshold_ * ellipsoid_threshold_;
}

template <int Dim>
double Shape<Dim>::volume() const {
  const double product = half_extent_.prod();
  if (kind_ == ShapeKind::kBox) return product * (1 << Dim);
  return Dim == 2 ? std::numbers::pi * product : 4.0 / 3.0 * std::numbers::pi * product;
}

template class Shape<2>;
template class Shape<3>;

}  // namespace meniscus
