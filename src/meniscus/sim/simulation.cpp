#include "meniscus/sim/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "meniscus/integration/predictor_corrector.hpp"
#include "meniscus/physics/density.hpp"
#include "meniscus/physics/equation_of_state.hpp"
#include "meniscus/physics/momentum.hpp"
#include "meniscus/physics/particle_shifting.hpp"
#include "meniscus/physics/viscous_stress.hpp"
#include "meniscus/surface/geometry_smoothing.hpp"

namespace meniscus {

namespace {

Reconstruction reconstruction_of(const std::string& name) {
  Reconstruction r = Reconstruction::kPaper;
  reconstruction_from_name(name, r);  // the case schema has checked the name
  return r;
}

}  // namespace

template <int Dim>
Simulation<Dim>::Simulation(const Case& c, ParticleStore<Dim> particles)
    : params_{c.fluid.density, c.fluid.sound_speed, c.fluid.viscosity,
              c.discretization.xsph_epsilon, c.smoothing_length()},
      limits_(time_step_limits(c)),
      kernel_(c.smoothing_length()),
      store_(std::move(particles)),
      reorder_every_(c.discretization.reorder_every),
      dt_(limits_.dt()) {
  params_.continuity = c.discretization.density == "continuity";
  params_.density_diffusion = params_.continuity ? c.discretization.density_diffusion : 0.0;
  params_.tensile_correction = c.discretization.tensile_correction;
  params_.spacing = c.discretization.spacing;
  params_.corrected_viscous_gradient = c.discretization.viscous_gradient == "corrected";
  shifting_ = c.discretization.shifting;
  density_next_.resize(store_.size());
  order_.reserve(store_.size());
  shepard_.scheme = c.surface.shepard == "lagged" ? ShepardScheme::kLagged : ShepardScheme::kConverged;
  if (c.surface.model == "zhang2010") {
    surface_.emplace(SurfaceParams{c.surface.detection_radius,
                                   reconstruction_of(c.surface.reconstruction),
                                   c.smoothing_length()});
    wide_detection_ = detection_list_radius() > list_radius() * (1.0 + 1e-12);
    surface_tension_ = c.fluid.surface_tension;
    smoothing_passes_ = static_cast<int>(c.surface.smoothing);
    spread_force_ = c.surface.force_spread == "kernel";
    delta_ = c.surface.delta == "kernel"  ? SurfaceDelta::kKernel
             : c.surface.delta == "patch" ? SurfaceDelta::kPatch
                                          : SurfaceDelta::kSpacing;
    interface_offset_ = c.surface.interface_offset * c.discretization.spacing;
    correct_momentum_ = surface_tension_ > 0.0 && c.surface.momentum_correction != "none";
    correct_torque_ = correct_momentum_ && c.surface.momentum_correction == "per_piece_angular";
  }
  refresh();
}

template <int Dim>
void Simulation<Dim>::refresh() {
  rebuild_neighbours();
  evaluate();
  check_finite("initial state");
}

template <int Dim>
double Simulation<Dim>::list_radius() const {
  return kernel_.support_radius() * (1.0 + kSkin);
}

template <int Dim>
double Simulation<Dim>::detection_list_radius() const {
  return surface_search_radius<Dim>(surface_->params()) * (1.0 + kSkin);
}

namespace {

// Adds the wall time since the last call to *slot.
class StageClock {
 public:
  StageClock() : last_(omp_get_wtime()) {}
  void charge(double& slot) {
    const double now = omp_get_wtime();
    slot += now - last_;
    last_ = now;
  }

 private:
  double last_;
};

}  // namespace

template <int Dim>
void Simulation<Dim>::build_lists() {
  cells_.build(store_.position, store_.owned, list_radius());
  if (wide_detection_) detection_cells_.build(store_.position, store_.owned, detection_list_radius());
  // The pieces follow the lists; they are relabelled by the next evaluation that needs them,
  // once, however many times the lists were built in between (reordering, shifting).
  pieces_stale_ = true;
}

template <int Dim>
void Simulation<Dim>::rebuild_neighbours() {
  if (reorder_every_ > 0 && steps_ % reorder_every_ == 0) {
    // Reorder owned particles by cell so that neighbours sit close in memory; ghosts stay last.
    cells_.build(store_.position, store_.owned, list_radius());
    order_.clear();
    for (const std::uint32_t k : cells_.cell_order()) {
      if (k < store_.owned) order_.push_back(k);
    }
    store_.permute(order_, permute_scratch_);
  }
  build_lists();
}

template <int Dim>
void Simulation<Dim>::evaluate() {
  const std::size_t owned = store_.owned;
  StageClock clock;
  if (surface_) surface_->detect(store_, detection_cells());
  clock.charge(stage_seconds_.detection);
  if (!params_.continuity) {
    summation_density(store_, cells_, kernel_, density_next_, density_work_, shepard_);  // Eqs 1-2
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    const double rho = params_.continuity ? store_.density[i] : density_next_[i];
    const double p = pressure_from_density(rho, params_.rest_density, params_.sound_speed);  // Eq 5
    store_.density[i] = rho;
    store_.pressure[i] = p;
    // Per-particle factors of the pair sums, computed once instead of once per pair.
    store_.volume[i] = store_.mass[i] / rho;
    store_.inv_density2[i] = 1.0 / (rho * rho);
    store_.pressure_term[i] = p * store_.inv_density2[i];
  }
  clock.charge(stage_seconds_.density);
  // A domain decomposition exchanges density and pressure of ghosts here.
  if (surface_) {
    surface_->reconstruct(store_, cells_);
    if (smoothing_passes_ > 0) {
      smooth_surface_geometry(store_, cells_, kernel_, smoothing_passes_, smooth_curvature_,
                              smooth_normal_);
    }
    if (interface_offset_ > 0.0) offset_curvature_to_interface(store_, interface_offset_);
  }
  if (surface_ && surface_tension_ > 0.0) {
    switch (delta_) {
      case SurfaceDelta::kKernel:
        surface_tension_force_kernel_delta(store_, cells_, kernel_, surface_tension_);
        break;
      case SurfaceDelta::kPatch:
        surface_tension_force_measured_patch(store_, cells_, kernel_.smoothing_length(),
                                             surface_tension_);
        break;
      case SurfaceDelta::kSpacing:
        surface_tension_force(store_, surface_tension_, params_.spacing);  // Eq 7
        break;
    }
    if (correct_momentum_) {
      if (pieces_stale_) {
        pieces_.label(cells_, store_.owned);
        pieces_stale_ = false;
      }
      removed_net_force_ = remove_net_surface_force(store_, pieces_, piece_force_, piece_volume_);
      if (correct_torque_) remove_net_surface_torque(store_, pieces_, piece_rotation_);
    }
    if (spread_force_) spread_surface_force(store_, cells_, kernel_, spread_scratch_);
  }
  clock.charge(stage_seconds_.reconstruction);
  if (params_.viscosity > 0.0) {
    viscous_stress(store_, cells_, kernel_, params_.viscosity,
                   params_.corrected_viscous_gradient);  // Eq 6
  }
  momentum_and_xsph(store_, cells_, kernel_, params_);  // Eqs 3-4
  clock.charge(stage_seconds_.forces);
}

template <int Dim>
void Simulation<Dim>::step(double until) {
  double dt = dt_;
  // Land exactly on `until` rather than overshoot it or leave a sliver of a step.
  if (time_ + dt * (1.0 + 1e-9) >= until) dt = until - time_;
  if (!(dt > 0.0)) return;

  const double start = omp_get_wtime();
  const double evaluated_before = stage_seconds_.detection + stage_seconds_.density +
                                  stage_seconds_.reconstruction + stage_seconds_.forces;
  double lists = 0.0;
  predict_half_step(store_, dt, params_.continuity);
  // The lists were built at the start of the step; they stay exact while every particle is
  // within half the skin of where it was.
  double max_move2 = 0.0;
  const std::size_t owned = store_.owned;
#pragma omp parallel for schedule(static) reduction(max : max_move2)
  for (std::size_t i = 0; i < owned; ++i) {
    max_move2 = std::max(max_move2, (store_.position[i] - store_.position0[i]).squaredNorm());
  }
  const double allowed = 0.5 * (list_radius() - list_radius() / (1.0 + kSkin));
  if (max_move2 > allowed * allowed) {
    const double t0 = omp_get_wtime();
    build_lists();
    lists += omp_get_wtime() - t0;
    ++skin_rebuilds_;
  }
  evaluate();
  // The mid-step force and velocity are the ones that advance the velocities over dt.
  if (surface_ && surface_tension_ > 0.0) surface_work_ += dt * surface_force_power(store_, energy_sums_);
  correct_full_step(store_, dt, params_.continuity);
  time_ += dt;
  ++steps_;
  double t0 = omp_get_wtime();
  rebuild_neighbours();
  lists += omp_get_wtime() - t0;
  if (shifting_ > 0.0) {
    shift_particles(store_, cells_, kernel_, shifting_, shift_);
    t0 = omp_get_wtime();
    build_lists();
    lists += omp_get_wtime() - t0;
  }
  evaluate();
  check_finite("step");
  const double evaluated = stage_seconds_.detection + stage_seconds_.density +
                           stage_seconds_.reconstruction + stage_seconds_.forces -
                           evaluated_before;
  stage_seconds_.neighbours += lists;
  stage_seconds_.integration += omp_get_wtime() - start - lists - evaluated;
}

template <int Dim>
void Simulation<Dim>::check_finite(const char* stage) const {
  // A particle faster than the sound speed means the weakly compressible model has broken down
  // (the flow speeds of these problems are a small fraction of c): an exploding run, stopped
  // here with a message rather than when its particles leave the neighbour grid.
  const double speed_limit2 = params_.sound_speed * params_.sound_speed;
  std::size_t first = store_.owned;
  const std::size_t owned = store_.owned;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < owned; ++i) {
    if (!store_.position[i].allFinite() || !store_.velocity[i].allFinite() ||
        !std::isfinite(store_.density[i]) || !store_.acceleration[i].allFinite() ||
        store_.velocity[i].squaredNorm() > speed_limit2) {
      first = std::min(first, i);
    }
  }
  if (first == owned) return;
  const std::size_t i = first;
  const char* what = !store_.position[i].allFinite()     ? "a non-finite position"
                     : !store_.velocity[i].allFinite()   ? "a non-finite velocity"
                     : !std::isfinite(store_.density[i]) ? "a non-finite density"
                     : !store_.acceleration[i].allFinite() ? "a non-finite acceleration"
                                                           : "a speed above the sound speed";
  throw NumericalError(fmt::format(
      "numerical failure ({}) at step {}, time {:.9g} s: particle {} has {} (density {:.6g} "
      "kg/m^3, speed {:.6g} m/s, sound speed {:.6g} m/s, at {})",
      stage, steps_, time_, store_.id[i], what, store_.density[i], store_.velocity[i].norm(),
      params_.sound_speed, fmt::join(store_.position[i].data(), store_.position[i].data() + Dim, ", ")));
}

template <int Dim>
Diagnostics<Dim> Simulation<Dim>::diagnostics() {
  Diagnostics<Dim> d = diagnostics_.compute(store_, params_.rest_density, params_.sound_speed);
  d.step = steps_;
  d.time = time_;
  d.dt = dt_;
  if (surface_ && surface_tension_ > 0.0) {
    d.surface_work = surface_work_;
    d.surface_energy =
        surface_tension_ *
        measured_surface_area(store_, cells_, kernel_.smoothing_length(), energy_sums_);
  }
  return d;
}

template <int Dim>
std::size_t Simulation<Dim>::bytes() const {
  return store_.bytes() + cells_.bytes() + detection_cells_.bytes() + permute_scratch_.bytes() +
         density_next_.capacity() * sizeof(double) +
         order_.capacity() * sizeof(std::size_t);
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace meniscus
