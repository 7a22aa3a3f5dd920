#pragma once
// Body-fitted particle layouts for fill = "relaxed". A lattice clipped to a curved shape is a
// staircase whose curvature errors are of order 1 / dx (docs/validation.md), far above the
// curvature of the shape, and its concave steps are under-dense.
//
// Circles, ellipses, spheres and ellipsoids are packed in the circle / sphere of the same area
// / volume, R = (prod semi_axes)^(1/Dim), and then mapped onto the shape by x_a -> x_a *
// semi_axis_a / R, which preserves volume (its Jacobian is 1). The packing starts from the
// clipped lattice (equal volumes dx^Dim, a uniform interior) and is relaxed by particle shifting
// (particle_shifting.hpp) with the outer layer held to the sphere of radius R - dx/2:
//   - particles farther than R - dx from the centre form the outer layer and are projected
//     onto that sphere after every sweep, so it stays smooth and half a spacing inside;
//   - the outer layer and the particles within the kernel support of it move only along it, so
//     the missing neighbours outside do not pull the packing outward;
//   - the rest move down the gradient of the particle concentration, which evens the spacing
//     where the staircase left it uneven.
// Rectangles and boxes are already body-fitted by the lattice (fill.hpp) and keep it.
#include <vector>

#include "meniscus/core/vector.hpp"
#include "meniscus/setup/shapes.hpp"

namespace meniscus {

struct PackingReport {
  int sweeps = 0;
  double last_max_shift = 0.0;  // m, in the last sweep
};

// Offsets from the shape's centre. Expects a kEllipsoid shape.
template <int Dim>
std::vector<Vec<Dim>> relaxed_packing(const Shape<Dim>& shape, double dx, int sweeps,
                                      PackingReport* report = nullptr);

extern template std::vector<Vec<2>> relaxed_packing<2>(const Shape<2>&, double, int, PackingReport*);
extern template std::vector<Vec<3>> relaxed_packing<3>(const Shape<3>&, double, int, PackingReport*);

}  // namespace meniscus
