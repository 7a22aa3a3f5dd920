#pragma once
// One SPH simulation: particles, neighbours and the right-hand side of the paper's equations,
// advanced by the predictor-corrector. Owns no output: the run driver decides what to write.
//
// Each evaluation of the right-hand side, in order:
//   1. free-surface detection (section 2.1.1 / 2.2.1), with [surface] model = "zhang2010";
//   2. density by summation, Shepard-normalised on surface particles (Eqs 1-2), or, with
//      [discretization] density = "continuity", the integrated density as it stands;
//   3. pressure from the equation of state (Eq 5);
//   4. interface reconstruction: outward normal and curvature of surface particles (then the
//      optional smoothing along the surface);
//   5. surface-tension force per unit volume on surface particles (Eq 7), with each connected
//      piece's net force removed ([surface] momentum_correction = "per_piece");
//   6. viscous stress tensor (Eq 6);
//   7. momentum and XSPH position rate (Eqs 3-4), and d rho/dt for the continuity density.
// After each step, with [discretization] shifting > 0, particles are shifted
// (particle_shifting.hpp) and the lists rebuilt before the step's final evaluation.
// Reconstruction runs at every evaluation, the predictor's included: the corrector is second
// order only if the force it averages in is the force of the predicted geometry, not a copy of
// the old one. Detection runs there too by default (the surface flags decide the density of
// Eq 2). [surface] detection = "per_step" detects once per step, on the step's final state, and
// the predictor's evaluation keeps those flags (and the exposure): half the detection time, and
// the same results where the surface layer does not change within a half step (the drops and
// collisions of cases/); where it does, at the square's corners, the run blows up at 1.8 ms
// (docs/performance.md).
// Neighbour lists are rebuilt once per step with a skin, so that they stay exact for the
// predicted state as long as no particle moves more than half the skin (checked each step).
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "meniscus/case/case.hpp"
#include "meniscus/core/particles.hpp"
#include "meniscus/integration/time_step.hpp"
#include "meniscus/kernels/cubic_spline.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/physics/density.hpp"
#include "meniscus/physics/fluid_params.hpp"
#include "meniscus/physics/surface_force.hpp"
#include "meniscus/sim/diagnostics.hpp"
#include "meniscus/surface/free_surface.hpp"

namespace meniscus {

// A numerical failure: names the step, time, particle and quantity. When it is thrown by
// step(), the simulation has been put back to the state at the start of that step (the last
// good state), re-evaluated, so that it can be written out and checkpointed.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The scalars a checkpoint needs besides the particle store.
struct SimulationState {
  double time = 0.0;
  long steps = 0;
  double dt = 0.0;
  double surface_work = 0.0;
  double viscous_work = 0.0;
  long skin_rebuilds = 0;
};

// Wall seconds spent in each part of the step, summed over the run (for summary.json and
// docs/performance.md).
struct StageSeconds {
  double neighbours = 0.0;      // cell lists, reordering, connected pieces
  double detection = 0.0;       // coverage test
  double density = 0.0;         // Eqs 1-2 and the equation of state
  double reconstruction = 0.0;  // interface fit, smoothing, surface force
  double forces = 0.0;          // viscous stress, momentum, XSPH
  double integration = 0.0;     // predictor, corrector, shifting, checks
  double total() const {
    return neighbours + detection + density + reconstruction + forces + integration;
  }
};

template <int Dim>
class Simulation {
 public:
  // Extra search radius, as a fraction of the kernel support, kept in the neighbour lists. A
  // particle moves v dt / 2 = 0.0125 h (v / (c / 10)) in the predictor half step, and the lists
  // stay exact up to kSkin h: 0.04 covers speeds up to c / 3 without a rebuild. Every skin pair
  // costs a full pair evaluation (a branch to skip them is slower), so it is kept small.
  static constexpr double kSkin = 0.04;

  Simulation(const Case& c, ParticleStore<Dim> particles);
  // Continues from a checkpoint: `particles` with every field as saved, derived ones included.
  // Only the neighbour lists are rebuilt (from the same positions in the same order, so they
  // are the same lists); nothing is re-evaluated, so the next step is bitwise the step the
  // saved run would have taken.
  Simulation(const Case& c, ParticleStore<Dim> particles, const SimulationState& resume);

  SimulationState state() const {
    return {time_, steps_, dt_, surface_work_, viscous_work_, skin_rebuilds_};
  }

  // Advances one step of size dt() (clipped so as not to pass `until`). With step_control =
  // "adaptive" dt() is first recomputed from the flow. Throws NumericalError, the state put
  // back to the start of the step, on a non-finite value, a speed above c, a particle outside
  // [domain] box, or a time step below time.dt_min.
  void step(double until = std::numeric_limits<double>::infinity());

  double time() const { return time_; }
  long steps() const { return steps_; }
  double dt() const { return dt_; }
  const TimeStepLimits& limits() const { return limits_; }
  const SphParams& params() const { return params_; }
  const CubicSpline<Dim>& kernel() const { return kernel_; }
  const CellList<Dim>& cells() const { return cells_; }
  // The free-surface treatment, or nullptr with [surface] model = "none".
  const FreeSurface<Dim>* surface() const { return surface_ ? &*surface_ : nullptr; }
  const DensityWorkspace& density_workspace() const { return density_work_; }

  const ParticleStore<Dim>& particles() const { return store_; }
  // Mutable access for tests and set-up (surface flags, velocities); call refresh() after.
  ParticleStore<Dim>& particles() { return store_; }
  // Rebuilds neighbours and re-evaluates the right-hand side at the current state.
  void refresh();

  Diagnostics<Dim> diagnostics();

  // Predictor steps that moved a particle farther than the skin allows and rebuilt the lists.
  long skin_rebuilds() const { return skin_rebuilds_; }

  // Largest net surface force of a connected piece before the correction (N in 3D, N/m in 2D),
  // at the last evaluation; 0 with the correction off.
  double removed_net_force() const { return removed_net_force_; }
  const ConnectedPieces& pieces() const { return pieces_; }
  const StageSeconds& stage_seconds() const { return stage_seconds_; }
  // Coverage tests run since construction: one per refresh, then two per step ("per_evaluation")
  // or one ("per_step").
  long detections() const { return detections_; }

  // Bytes held by particles and neighbour lists.
  std::size_t bytes() const;

 private:
  void rebuild_neighbours();
  void build_lists();
  void label_pieces();  // pieces_ on the current lists, if they changed
  // `detect`: run the coverage test first; false keeps the surface flags as they are.
  void evaluate(bool detect = true);
  void check_finite(const char* stage) const;
  // The first owned particle with a non-finite or out-of-range value, and what is wrong with
  // it; {owned, nullptr} when all are good. Accelerations only with `acceleration`.
  std::pair<std::size_t, const char*> first_bad_particle(bool acceleration) const;
  std::string failure_message(const char* stage, std::size_t i, const char* what) const;
  void update_time_step();
  // Puts the state of the start of the step back (position0, velocity0, density0) and
  // re-evaluates it: the last good state.
  void roll_back(const SimulationState& start);
  double list_radius() const;
  double detection_list_radius() const;
  const CellList<Dim>& detection_cells() const { return wide_detection_ ? detection_cells_ : cells_; }

  // `resume`: nullptr for a new run.
  Simulation(const Case& c, ParticleStore<Dim> particles, const SimulationState* resume);
  void init(const Case& c);

  SphParams params_;
  TimeStepLimits limits_;
  bool adaptive_dt_ = false;
  double dt_min_ = 0.0;
  Case case_;  // for the flow limits of the adaptive step
  bool has_box_ = false;
  Vec<Dim> box_min_ = Vec<Dim>::Zero(), box_max_ = Vec<Dim>::Zero();
  CubicSpline<Dim> kernel_;
  ParticleStore<Dim> store_;
  CellList<Dim> cells_;  // to the kernel support 2h: every pair loop
  // A coverage radius r above h reaches 2r: those longer lists serve the detection alone, so the
  // pair loops do not walk neighbours their kernel does not see (3D, r = 1.3 h: 2.2x the pairs).
  bool wide_detection_ = false;
  CellList<Dim> detection_cells_;
  PermutationScratch<Dim> permute_scratch_;
  DiagnosticsCalculator<Dim> diagnostics_;
  std::vector<double> density_next_;
  DensityWorkspace density_work_;
  std::optional<FreeSurface<Dim>> surface_;
  double surface_tension_ = 0.0;
  bool detect_at_prediction_ = false;  // [surface] detection = "per_evaluation"
  long detections_ = 0;
  bool correct_momentum_ = false;
  ConnectedPieces pieces_;
  bool pieces_stale_ = true;  // the lists changed since pieces_ was labelled
  std::vector<Vec<Dim>> piece_force_;
  std::vector<double> piece_volume_;
  PieceRotation piece_rotation_;  // momentum_correction = "per_piece_angular"
  bool correct_torque_ = false;
  double removed_net_force_ = 0.0;
  double surface_work_ = 0.0;  // J (N m per m in 2D), Diagnostics::surface_work
  double viscous_work_ = 0.0;  // J (J/m in 2D), Diagnostics::viscous_work
  std::vector<double> energy_sums_;  // block sums of the energy budget
  StageSeconds stage_seconds_;
  // [surface] delta: which of Eq 7's delta functions (surface_force.hpp).
  enum class SurfaceDelta { kSpacing, kPatch } delta_ = SurfaceDelta::kSpacing;
  double shifting_ = 0.0;
  std::vector<Vec<Dim>> shift_;
  PieceRotation viscous_rotation_;  // remove_viscous_torque's work space
  bool correct_shift_rotation_ = false;  // shifting_correction = "per_piece_angular"
  PieceRotation shift_rotation_;
  std::vector<std::size_t> order_;
  int reorder_every_ = 0;
  double time_ = 0.0;
  double dt_ = 0.0;
  long steps_ = 0;
  long skin_rebuilds_ = 0;
};

}  // namespace meniscus
