#pragma once
// Body-fitted particle layouts for fill = "relaxed" (layers) and fill = "packed". A lattice clipped to a curved shape is a
// staircase whose curvature errors are of order 1 / dx (docs/validation.md), far above the
// curvature of the shape, and its concave steps are under-dense.
//
// fill = "packed": circles, ellipses, spheres and ellipsoids start from the clipped lattice (equal volumes
// dx^Dim, a uniform interior), which is then relaxed by particle shifting
// (particle_shifting.hpp) with its outer layer held to the ellipsoid half a spacing inside the
// surface (semi-axes a - dx/2):
//   - particles outside the ellipsoid a spacing inside (a - dx) form the outer layer and are
//     projected radially onto the layer ellipsoid after every sweep, so it stays smooth;
//   - the outer layer and the particles within the kernel support of it move only along it, so
//     the missing neighbours outside do not pull the packing outward;
//   - the rest move down the gradient of the particle concentration, which evens the spacing
//     where the staircase left it uneven.
//
// fill = "relaxed" (the default): concentric layers instead, a particle at the centre and K = round(R/dx - 1/2)
// rings / shells of the circle / sphere of the same volume, R = (prod semi_axes)^(1/Dim), at
// radii k dr, dr = (R - dx/2) / K, each with points a spacing dx apart along it, so that every
// surface particle carries the interface patch dx^(Dim-1) of Eq 7's force per particle (2D: an
// even number, equally spaced, rings staggered, symmetric about both axes; 3D: a golden-spiral
// set per shell, each shell turned differently), then stretched onto the shape by
// x_a -> x_a semi_axis_a / R (volume-preserving). Regular layers under the surface, a hexagonal
// packing near the centre.
// relax.packing_rings = M > 0 with fill = "packed": the outer M layers of the layered fill, held
// in place, around a packed core (the clipped lattice of the circle / sphere ending half a layer
// spacing inside them, relaxed by shifting with every neighbourhood complete). The plain packing
// keeps the clipped lattice's depths in the band within the kernel support of the surface,
// which the Laplace pressure then pushes coherently (docs/validation.md); the layers sit one
// spacing apart there, and the core stays disordered (a lattice of layers all the way in is a
// crystal, measured ~14 % fast in 2D).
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

template <int Dim>
std::vector<Vec<Dim>> layered_points(const Shape<Dim>& shape, double dx);

// The packed core under `rings` held layers (above); all layers when the body has no more.
template <int Dim>
std::vector<Vec<Dim>> ringed_packing(const Shape<Dim>& shape, double dx, int rings, int sweeps,
                                     PackingReport* report = nullptr);

extern template std::vector<Vec<2>> layered_points<2>(const Shape<2>&, double);
extern template std::vector<Vec<3>> layered_points<3>(const Shape<3>&, double);
extern template std::vector<Vec<2>> relaxed_packing<2>(const Shape<2>&, double, int, PackingReport*);
extern template std::vector<Vec<3>> relaxed_packing<3>(const Shape<3>&, double, int, PackingReport*);
extern template std::vector<Vec<2>> ringed_packing<2>(const Shape<2>&, double, int, int, PackingReport*);
extern template std::vector<Vec<3>> ringed_packing<3>(const Shape<3>&, double, int, int, PackingReport*);

}  // namespace meniscus
