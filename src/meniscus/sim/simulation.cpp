#include "meniscus/sim/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "meniscus/integration/predictor_corrector.hpp"
#include "meniscus/physics/density.hpp"
#include "meniscus/physics/density_gradient.hpp"
#include "meniscus/physics/equation_of_state.hpp"
#include "meniscus/physics/momentum.hpp"
#include "meniscus/physics/particle_shifting.hpp"
#include "meniscus/physics/viscous_stress.hpp"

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
    : Simulation(c, std::move(particles), nullptr) {}

template <int Dim>
Simulation<Dim>::Simulation(const Case& c, ParticleStore<Dim> particles,
                            const SimulationState& resume)
    : Simulation(c, std::move(particles), &resume) {}

template <int Dim>
Simulation<Dim>::Simulation(const Case& c, ParticleStore<Dim> particles,
                            const SimulationState* resume)
    : params_{c.fluid.density, c.fluid.sound_speed, c.fluid.viscosity,
              c.discretization.xsph_epsilon, c.smoothing_length()},
      limits_(time_step_limits(c)),
      kernel_(c.smoothing_length()),
      store_(std::move(particles)),
      reorder_every_(c.discretization.reorder_every),
      dt_(limits_.dt()) {
  init(c);
  if (resume == nullptr) {
    refresh();
    update_time_step();
    return;
  }
  time_ = resume->time;
  dt_ = resume->dt;
  steps_ = resume->steps;
  skin_rebuilds_ = resume->skin_rebuilds;
  surface_work_ = resume->surface_work;
  viscous_work_ = resume->viscous_work;
  build_lists();
}

template <int Dim>
void Simulation<Dim>::init(const Case& c) {
  case_ = c;
  adaptive_dt_ = c.time.step_control == "adaptive";
  dt_min_ = c.time.dt_min;
  has_box_ = c.domain.has_box();
  if (has_box_) {
    for (int d = 0; d < Dim; ++d) {
      box_min_[d] = c.domain.box_min[d];
      box_max_[d] = c.domain.box_max[d];
    }
  }
  params_.continuity = c.discretization.density == "continuity";
  params_.density_diffusion = params_.continuity ? c.discretization.density_diffusion : 0.0;
  params_.corrected_density_diffusion =
      params_.density_diffusion > 0.0 && c.discretization.density_diffusion_form == "corrected";
  params_.tensile_correction = c.discretization.tensile_correction;
  params_.spacing = c.discretization.spacing;
  params_.corrected_viscous_gradient = c.discretization.viscous_gradient == "corrected";
  shifting_ = c.discretization.shifting;
  correct_shift_rotation_ = c.discretization.shifting_correction == "per_piece_angular";
  density_next_.resize(store_.size());
  order_.reserve(store_.size());
  if (c.surface.model == "zhang2010") {
    surface_.emplace(SurfaceParams{c.surface.detection_radius,
                                   reconstruction_of(c.surface.reconstruction),
                                   c.smoothing_length(), plane_frame_below_cosine(c.surface.frame),
                                   c.discretization.spacing});
    detect_at_prediction_ = c.surface.detection == "per_evaluation";
    wide_detection_ = detection_list_radius() > list_radius() * (1.0 + 1e-12);
    surface_tension_ = c.fluid.surface_tension;
    delta_ = c.surface.delta == "patch" ? SurfaceDelta::kPatch : SurfaceDelta::kSpacing;
    correct_momentum_ = surface_tension_ > 0.0 && c.surface.momentum_correction != "none";
    correct_torque_ = correct_momentum_ && c.surface.momentum_correction == "per_piece_angular";
  }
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
  if (wide_detection_) {
    // The kernel rows are the detection rows cut to the kernel's reach: cheaper than a second
    // cell scan (3D head-on collision to 0.4 ms: the lists stage 3.37 -> 2.56 s).
    detection_cells_.build(store_.position, store_.owned, detection_list_radius());
    cells_.build_within(detection_cells_, store_.position, list_radius());
  } else {
    cells_.build(store_.position, store_.owned, list_radius());
  }
  // The pieces follow the lists; they are relabelled by the next evaluation that needs them,
  // once, however many times the lists were built in between (reordering, shifting).
  pieces_stale_ = true;
}

template <int Dim>
void Simulation<Dim>::label_pieces() {
  if (!pieces_stale_) return;
  pieces_.label(cells_, store_.owned);
  pieces_stale_ = false;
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
void Simulation<Dim>::evaluate(bool detect) {
  const std::size_t owned = store_.owned;
  StageClock clock;
  if (surface_ && detect) {
    surface_->detect(store_, detection_cells());
    ++detections_;
  }
  clock.charge(stage_seconds_.detection);
  if (!params_.continuity) {
    summation_density(store_, cells_, kernel_, density_next_, density_work_);  // Eqs 1-2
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
  if (surface_) surface_->reconstruct(store_, cells_);
  if (surface_ && surface_tension_ > 0.0) {
    switch (delta_) {
      case SurfaceDelta::kPatch:
        surface_tension_force_measured_patch(store_, cells_, kernel_.smoothing_length(),
                                             surface_tension_);
        break;
      case SurfaceDelta::kSpacing:
        surface_tension_force(store_, surface_tension_, params_.spacing);  // Eq 7
        break;
    }
    if (correct_momentum_) {
      label_pieces();
      removed_net_force_ = remove_net_surface_force(store_, pieces_, piece_force_, piece_volume_);
      if (correct_torque_) remove_net_surface_torque(store_, pieces_, piece_rotation_);
    }
  }
  clock.charge(stage_seconds_.reconstruction);
  if (params_.viscosity > 0.0) {
    viscous_stress(store_, cells_, kernel_, params_.viscosity,
                   params_.corrected_viscous_gradient);  // Eq 6
  }
  if (params_.corrected_density_diffusion) {
    density_gradient(store_, cells_, kernel_);
    // A domain decomposition exchanges the ghosts' density gradients here.
  }
  momentum_and_xsph(store_, cells_, kernel_, params_);  // Eqs 3-4
  if (params_.viscosity > 0.0 && params_.corrected_viscous_gradient) {
    label_pieces();
    remove_viscous_torque(store_, pieces_, viscous_rotation_);
  }
  clock.charge(stage_seconds_.forces);
}

template <int Dim>
void Simulation<Dim>::update_time_step() {
  if (adaptive_dt_) {
    double max_speed2 = 0.0, max_accel2 = 0.0;
    const std::size_t owned = store_.owned;
#pragma omp parallel for schedule(static) reduction(max : max_speed2, max_accel2)
    for (std::size_t i = 0; i < owned; ++i) {
      max_speed2 = std::max(max_speed2, store_.velocity[i].squaredNorm());
      max_accel2 = std::max(max_accel2, store_.acceleration[i].squaredNorm());
    }
    set_flow_limits(limits_, case_, std::sqrt(max_speed2), std::sqrt(max_accel2));
    dt_ = limits_.dt();
  }
  if (dt_ < dt_min_) {
    throw NumericalError(fmt::format(
        "numerical failure at step {}, time {:.9g} s: the time step {:.6g} s (set by the {} limit) "
        "fell below time.dt_min = {:.6g} s",
        steps_, time_, dt_, limits_.binding(), dt_min_));
  }
}

template <int Dim>
void Simulation<Dim>::step(double until) {
  update_time_step();  // throws before anything has moved
  double dt = dt_;
  // Land exactly on `until` rather than overshoot it or leave a sliver of a step.
  if (time_ + dt * (1.0 + 1e-9) >= until) dt = until - time_;
  if (!(dt > 0.0)) return;

  const SimulationState start_state = state();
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
  // The lists are not reordered within the step, so the flags of its start still index the
  // same particles.
  evaluate(detect_at_prediction_);
  // The mid-step force and velocity are the ones that advance the velocities over dt.
  if (surface_ && surface_tension_ > 0.0) surface_work_ += dt * surface_force_power(store_, energy_sums_);
  if (params_.viscosity > 0.0) viscous_work_ += dt * viscous_force_power(store_, energy_sums_);
  correct_full_step(store_, dt, params_.continuity);
  time_ += dt;
  ++steps_;
  // Checked before the lists are rebuilt, so that the message names the state as the step left
  // it, and no reordering has happened before the roll-back.
  if (const auto [i, what] = first_bad_particle(false); what != nullptr) {
    const std::string message = failure_message("step", i, what);
    roll_back(start_state);
    throw NumericalError(message);
  }
  double t0 = omp_get_wtime();
  rebuild_neighbours();
  lists += omp_get_wtime() - t0;
  if (shifting_ > 0.0) {
    shift_particles(store_, cells_, kernel_, shifting_, shift_);
    if (correct_shift_rotation_) {
      t0 = omp_get_wtime();
      label_pieces();  // on the lists the shift used; its time counts as the lists'
      lists += omp_get_wtime() - t0;
      remove_shift_rotation(store_, pieces_, shift_, shift_rotation_);
    }
    t0 = omp_get_wtime();
    build_lists();
    lists += omp_get_wtime() - t0;
  }
  evaluate();
  if (const auto [i, what] = first_bad_particle(true); what != nullptr) {
    const std::string message = failure_message("step", i, what);
    roll_back(start_state);
    throw NumericalError(message);
  }
  const double evaluated = stage_seconds_.detection + stage_seconds_.density +
                           stage_seconds_.reconstruction + stage_seconds_.forces -
                           evaluated_before;
  stage_seconds_.neighbours += lists;
  stage_seconds_.integration += omp_get_wtime() - start - lists - evaluated;
}

template <int Dim>
void Simulation<Dim>::roll_back(const SimulationState& start) {
  // position0 / velocity0 / density0 were permuted with everything else if the lists were
  // reordered, and shifting (with its rotation correction) runs after the step: they are the
  // start of the step.
  const std::size_t owned = store_.owned;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < owned; ++i) {
    store_.position[i] = store_.position0[i];
    store_.velocity[i] = store_.velocity0[i];
    if (params_.continuity) store_.density[i] = store_.density0[i];
  }
  time_ = start.time;
  steps_ = start.steps;
  surface_work_ = start.surface_work;
  viscous_work_ = start.viscous_work;
  build_lists();
  evaluate();
}

template <int Dim>
std::pair<std::size_t, const char*> Simulation<Dim>::first_bad_particle(bool acceleration) const {
  // A particle faster than the sound speed means the weakly compressible model has broken down
  // (the flow speeds of these problems are a small fraction of c): an exploding run, stopped
  // here with a message rather than when its particles leave the neighbour grid.
  const double speed_limit2 = params_.sound_speed * params_.sound_speed;
  const std::size_t owned = store_.owned;
  auto bad = [&](std::size_t i) -> const char* {
    const Vec<Dim>& x = store_.position[i];
    if (!x.allFinite()) return "a non-finite position";
    if (!store_.velocity[i].allFinite()) return "a non-finite velocity";
    if (!std::isfinite(store_.density[i])) return "a non-finite density";
    if (acceleration && !store_.acceleration[i].allFinite()) return "a non-finite acceleration";
    if (store_.velocity[i].squaredNorm() > speed_limit2) return "a speed above the sound speed";
    if (has_box_ && ((x.array() < box_min_.array()).any() || (x.array() > box_max_.array()).any())) {
      return "left the [domain] box";
    }
    return nullptr;
  };
  std::size_t first = owned;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < owned; ++i) {
    if (bad(i) != nullptr) first = std::min(first, i);
  }
  return {first, first < owned ? bad(first) : nullptr};
}

template <int Dim>
std::string Simulation<Dim>::failure_message(const char* stage, std::size_t i, const char* what) const {
  const Vec<Dim>& x = store_.position[i];
  std::string box;
  if (has_box_) {
    box = fmt::format("; box [{}] to [{}] m", fmt::join(box_min_.data(), box_min_.data() + Dim, ", "),
                      fmt::join(box_max_.data(), box_max_.data() + Dim, ", "));
  }
  return fmt::format(
      "numerical failure ({}) at step {}, time {:.9g} s: particle {} has {} (density {:.6g} "
      "kg/m^3, speed {:.6g} m/s, sound speed {:.6g} m/s, acceleration {:.6g} m/s^2, at {} m{})",
      stage, steps_, time_, store_.id[i], what, store_.density[i], store_.velocity[i].norm(),
      params_.sound_speed, store_.acceleration[i].norm(), fmt::join(x.data(), x.data() + Dim, ", "), box);
}

template <int Dim>
void Simulation<Dim>::check_finite(const char* stage) const {
  if (const auto [i, what] = first_bad_particle(true); what != nullptr) {
    throw NumericalError(failure_message(stage, i, what));
  }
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
  d.viscous_work = viscous_work_;
  d.total_energy = d.kinetic_energy + d.compression_energy + d.surface_energy;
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
