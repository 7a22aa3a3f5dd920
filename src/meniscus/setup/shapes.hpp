#pragma once
// Body shapes of the initial condition. Circles, ellipses, spheres and ellipsoids are one kind
// (an axis-aligned ellipsoid with semi-axes), rectangles and boxes another (half side lengths),
// so every shape is a centre, a half-extent per axis and a kind.
#include <string>

#include "meniscus/case/case.hpp"
#include "meniscus/core/ball_radius.hpp"
#include "meniscus/core/vector.hpp"

namespace meniscus {

enum class ShapeKind { kEllipsoid, kBox };

template <int Dim>
class Shape {
 public:
  using V = Vec<Dim>;

  // Relative boundary tolerance, in units of the spacing: lattice points that sit on the
  // boundary in exact arithmetic (a 30.5 dx box, say) are then always outside, whatever the
  // rounding of the last bit.
  static constexpr double kTolerance = 1e-9;

  // `tolerance` is an absolute distance: points closer than it to the boundary are outside.
  Shape(ShapeKind kind, const V& center, const V& half_extent, double tolerance);

  // The shape of a validated body; `spacing` sets the tolerance (kTolerance * spacing).
  // Throws std::invalid_argument for a body the case reader would have refused (a shape of the
  // other dimension, vectors of the wrong length): calling it on one is a programming error.
  static Shape from_body(const BodySpec& body, double spacing);

  // Strictly inside, by more than the tolerance.
  bool contains(const V& x) const { return contains_offset(x - center_); }
  // Same, for a point given relative to the centre. The lattice fill tests offsets so that
  // mirror-image points get mirror-image answers exactly (negation is exact, x - c is not).
  bool contains_offset(const V& d) const;

  ShapeKind kind() const { return kind_; }
  const V& center() const { return center_; }
  const V& half_extent() const { return half_extent_; }
  V lower() const { return center_ - half_extent_; }  // bounding box
  V upper() const { return center_ + half_extent_; }
  double volume() const;  // area in 2D
  // The radius of the circle / sphere of the same area / volume.
  double equivalent_radius() const { return ball_radius(Dim, volume()); }

 private:
  ShapeKind kind_;
  V center_;
  V half_extent_;
  double tolerance_;
  double ellipsoid_threshold_;  // 1 - tolerance / largest semi-axis, on the normalised radius
};

extern template class Shape<2>;
extern template class Shape<3>;

}  // namespace meniscus
