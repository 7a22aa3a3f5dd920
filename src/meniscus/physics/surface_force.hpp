#pragma once
// Eq (7): the surface-tension force per unit volume on surface particles only,
//   f_i = sigma kappa_i n_paper / dx   (the delta function of the interface taken as 1 / dx),
// with kappa the total curvature (NOTES.md) and n_paper toward the centre of curvature. The
// store holds the outward normal and a curvature signed positive where the surface is convex,
// so the same force is -sigma kappa_i n_i / dx with no case split (free_surface.hpp).
//
// The paper's particles all have volume dx^dim, so its 1 / dx is a patch of interface dx^(dim-1)
// per particle volume dx^dim. The quiet start gives particles their own masses (fill.hpp), and
// a surface particle's volume V_i = m_i / rho_i is then not dx^dim (up to ~30 % more on the
// rim). Applied per unit volume as printed, Eq 7 would make the force per particle, and so the
// Laplace pressure, scale with V_i. We keep the paper's force per particle instead,
//   f_i = -sigma kappa_i n_i dx^(dim-1) / V_i,
// which is Eq 7 exactly when V_i = dx^dim (the lattice fill) and gives the Laplace pressure
// sigma kappa whatever the masses.
#include <cstdint>
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/physics/connected_pieces.hpp"
#include "meniscus/physics/piece_rotation.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Writes store.body_force for the owned particles: Eq 7 on surface particles, zero elsewhere.
// Reads store.volume (set by the density stage).
template <int Dim>
void surface_tension_force(ParticleStore<Dim>& store, double surface_tension, double spacing);

// Eq 7 with the interface patch each surface particle carries measured instead of assumed
// ([surface] delta = "patch"): the number density of surface particles around i,
// sum_j W_{dim-1}(r_ij) over the particle and its surface neighbours on the same face
// (n_i . n_j > 0), W_{dim-1} the cubic spline one dimension down, is turned back into the
// spacing s_i of a regular row (2D) or square grid (3D) with that density, and the patch is
// s_i^(dim-1). On a surface spaced dx that is the paper's dx^(dim-1); where the surface has
// stretched and its particles spread apart, each carries the larger patch, so the force per
// unit area stays sigma kappa:
//   f_i = -sigma kappa_i n_i s_i^(dim-1) / V_i.
// s_i is read within the calibration table's range, [0.5 h, 2 h].
inline constexpr double kMeasuredSpacingMax = 2.0;  // / h
template <int Dim>
void surface_tension_force_measured_patch(ParticleStore<Dim>& store, const CellList<Dim>& cells,
                                          double smoothing_length, double surface_tension);

// The interface area sum_i s_i^(dim-1) over the surface particles, with the patch of
// surface_tension_force_measured_patch (m^2 in 3D, m in 2D). Needs the normals of the last
// reconstruction. sigma times it is the surface energy of the energy budget (diagnostics.csv).
// `scratch` holds block sums (the total does not depend on the thread count).
template <int Dim>
double measured_surface_area(const ParticleStore<Dim>& store, const CellList<Dim>& cells,
                             double smoothing_length, std::vector<double>& scratch);

// The power of the surface force, sum_i V_i f_i . v_i (W in 3D, W/m in 2D), with f_i in
// store.body_force: integrated over a run it should match minus the change of sigma times the
// area, and any surplus is energy the discrete force injects.
template <int Dim>
double surface_force_power(const ParticleStore<Dim>& store, std::vector<double>& scratch);

// The conservative correction of the paper's force, which is not pairwise: the discrete sum of
// Eq 7 over a closed surface is not exactly zero, so an isolated drop would accelerate. Each
// connected piece's net surface force, sum_i V_i f_i with V_i = m_i / rho_i (what the momentum
// equation applies), is removed as a uniform force per unit volume over that piece's surface
// particles. Linear momentum is then conserved to round-off. Returns the largest net force
// removed (N in 3D, N/m in 2D), for diagnostics.
template <int Dim>
double remove_net_surface_force(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                                std::vector<Vec<Dim>>& net_force, std::vector<double>& surface_volume);

// The angular counterpart ([surface] momentum_correction = "per_piece_angular", after the
// force correction): each piece's net torque of the surface force about the centroid c of its
// surface particles, T = sum_i V_i (x_i - c) x f_i, is removed by a rigid-rotation force per
// unit volume g_i = w x (x_i - c) over the same particles, with w solving
// sum_i V_i (x_i - c) x (w x (x_i - c)) = -T (2D: w = -T / sum V_i |x_i - c|^2). It adds no net
// force (sum V_i (x_i - c) = 0), so linear momentum stays conserved, and the surface force then
// conserves angular momentum as well. Returns the largest torque removed.
template <int Dim>
double remove_net_surface_torque(ParticleStore<Dim>& store, const ConnectedPieces& pieces,
                                 PieceRotation& work);

}  // namespace meniscus
