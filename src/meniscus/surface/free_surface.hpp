#pragma once
// Free-surface particles and the interface through them (Zhang 2010, sections 2.1-2.2).
//
//   detect_free_surface: the coverage test, Dilts (2000) arcs in 2D, Haque & Dilts (2007)
//     spheres in 3D (Eq 8): a particle is on the surface when its circle / sphere of radius
//     r = detection_radius * h is not fully covered by those of its neighbours.
//   reconstruct_interface: per surface particle, a local frame (origin at the mean of its
//     neighbours, axis toward the particle; Eqs 9-15 / 21-29), a fit of the interface through it
//     and its surface neighbours in that frame (Lagrange polynomial, Eqs 16-17 / MLS with a
//     quadratic basis, Eqs 30-47), and from the fit the outward unit normal n and the signed
//     total curvature kappa (Eqs 18-20 / 50-59, read as NOTES.md says: kappa = k1 + k2 in 3D,
//     positive where the surface is convex, as on a drop). The paper's force sigma kappa n_paper
//     / dx (Eq 7), with n_paper toward the centre of curvature, is then -sigma kappa n / dx:
//     one formula, no case split on the sign of P''.
//
// Both are exact and deterministic (independent of the thread count), O(N Na) in 2D and
// O(N Na^2) in 3D, parallel with OpenMP and free of allocation once warmed up.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

enum class Reconstruction {
  kPaper,      // 2D: 3-point Lagrange; 3D: quadratic MLS (the paper's method)
  kHighOrder,  // 2D: 5-point (quartic) Lagrange stencil; 3D: quartic MLS, reach 4h, frame refitted
  // 2D: weighted least-squares quadratic (with its own offset, so it need not pass through the
  // particle) over every surface neighbour within 2h on the particle's face of the surface;
  // robust to disorder where the 3-point interpolation amplifies it. 3D: the paper's MLS.
  kLeastSquares,
};

// The case-file and command-line names of the reconstructions: paper, high_order,
// least_squares. reconstruction_from_name returns false for any other name.
const char* reconstruction_name(Reconstruction r);
bool reconstruction_from_name(std::string_view name, Reconstruction& out);

struct SurfaceParams {
  double detection_radius = 1.0;  // r / h of the coverage circle or sphere
  Reconstruction reconstruction = Reconstruction::kPaper;
  double smoothing_length = 0.0;  // h
  // 3D fit frame: z' normal to the surface neighbours' plane where z' from O' is tilted from
  // that normal by more than the angle whose cosine this is (1: always; -2: never, the paper's).
  double plane_frame_below_cosine = -2.0;
  // Lattice spacing dx of the exposure's reference face (0: h).
  double spacing = 0.0;
};

// Per-particle outcome of the reconstruction, for diagnostics and tests.
enum class FitStatus : std::uint8_t {
  kOk = 0,
  kFallback = 1,   // the preferred stencil was ill-posed; a lower-order or least-squares fit was used
  kFailed = 2,     // no usable fit (too few surface neighbours): curvature 0, normal from coverage
};

// How far the neighbour lists given to detect() and reconstruct() must reach: coverage reaches
// 2 r, the frame and the 2D stencils the kernel support 2h. The 3D fit reaches further (3h or
// 4h) but only among surface particles: reconstruct() finds those itself.
// surface.frame as SurfaceParams::plane_frame_below_cosine: paper -2 (never), guarded cos 45
// degrees.
inline double plane_frame_below_cosine(const std::string& frame) {
  return frame == "guarded" ? 0.7071067811865476 : -2.0;
}

template <int Dim>
inline double surface_search_radius(const SurfaceParams& p) {
  return std::max(2.0 * p.detection_radius, 2.0) * p.smoothing_length;
}

// Workspace reused between calls so that the time loop allocates nothing.
template <int Dim>
struct SurfaceWorkspace;

template <int Dim>
class FreeSurface {
 public:
  explicit FreeSurface(const SurfaceParams& params);
  ~FreeSurface();
  FreeSurface(FreeSurface&&) noexcept;
  FreeSurface& operator=(FreeSurface&&) noexcept;

  // Sets store.surface[i] (1 on the surface, 0 inside) for the owned particles, from the
  // neighbour lists (which must reach at least 2 r). Also stores a first outward direction per
  // surface particle (2D: the middle of the widest uncovered arc; 3D: the mean direction of the
  // uncovered rim points) in store.normal, used where the fit fails, and its exposure in
  // store.exposure: the total uncovered arc (2D) or the length of the uncovered set's boundary
  // on the sphere (3D), over the same for a particle on a flat face of the square / cubic
  // lattice of spacing dx. It is about 1 on a drop's outer layer and grows from 0 as a gap
  // opens above a particle, so it tells a particle just uncovered from the outer layer. A
  // particle with no neighbour within 2 r counts the whole circle (2D) or a great circle (3D);
  // interior particles get 0.
  void detect(ParticleStore<Dim>& store, const CellList<Dim>& cells);

  // For every owned particle with store.surface set: store.normal (outward unit normal) and
  // store.curvature (signed total curvature, 1/m; 1/R on a circle of radius R, 2/R on a sphere).
  // Interior particles get normal 0 and curvature 0. Reads the surface flags of all particles.
  void reconstruct(ParticleStore<Dim>& store, const CellList<Dim>& cells);

  // Status of the last reconstruction, per owned particle (kOk for interior ones).
  const std::vector<FitStatus>& fit_status() const;

  const SurfaceParams& params() const { return params_; }

 private:
  SurfaceParams params_;
  std::unique_ptr<SurfaceWorkspace<Dim>> work_;
  double flat_face_exposure_ = 1.0;  // store.exposure's reference, not normalised
};

// Each dimension defines its members in its own file (free_surface_2d.cpp, free_surface_3d.cpp).
template <> FreeSurface<2>::FreeSurface(const SurfaceParams& params);
template <> FreeSurface<2>::~FreeSurface();
template <> FreeSurface<2>::FreeSurface(FreeSurface&&) noexcept;
template <> FreeSurface<2>& FreeSurface<2>::operator=(FreeSurface&&) noexcept;
template <> void FreeSurface<2>::detect(ParticleStore<2>&, const CellList<2>&);
template <> void FreeSurface<2>::reconstruct(ParticleStore<2>&, const CellList<2>&);
template <> const std::vector<FitStatus>& FreeSurface<2>::fit_status() const;
template <> FreeSurface<3>::FreeSurface(const SurfaceParams& params);
template <> FreeSurface<3>::~FreeSurface();
template <> FreeSurface<3>::FreeSurface(FreeSurface&&) noexcept;
template <> FreeSurface<3>& FreeSurface<3>::operator=(FreeSurface&&) noexcept;
template <> void FreeSurface<3>::detect(ParticleStore<3>&, const CellList<3>&);
template <> void FreeSurface<3>::reconstruct(ParticleStore<3>&, const CellList<3>&);
template <> const std::vector<FitStatus>& FreeSurface<3>::fit_status() const;

}  // namespace meniscus
