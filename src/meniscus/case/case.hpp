#pragma once
// A validated, fully resolved case: every key has its value (given or default), in SI units.
// Vectors are stored with `dimension` components; the engine converts them to Vec<Dim>.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace meniscus {

// Bad input: names the file, the key and the reason. Thrown by the case reader, caught in main.
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string file, std::string key, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_, reason_;
};

struct FluidParams {
  double density = 1000.0;        // rho0, kg/m^3
  double viscosity = 1.0e-3;      // dynamic, Pa s
  double sound_speed = 20.0;      // c, m/s
  double surface_tension = 0.0;   // sigma, N/m

  friend bool operator==(const FluidParams&, const FluidParams&) = default;
};

// The method's choices below default to Meniscus's method, the same for every case (the reasons
// are in docs/method.md) but for two that the dimension decides (apply_method_preset: the
// defaults here are the 2D ones); apply_method_preset sets them to a named method.
struct DiscretizationParams {
  double spacing = 2.5e-4;        // initial particle spacing dx, m
  double smoothing_ratio = 1.0;   // h / dx
  double xsph_epsilon = 0.5;      // Eq 4
  int reorder_every = 50;         // steps between cell reorderings (0: never)
  std::string density = "continuity";  // continuity | summation (Eqs 1-2, the paper's)
  std::string viscous_gradient = "corrected";  // corrected | plain (viscous_stress.hpp)
  double density_diffusion = 0.1;  // delta of the delta-SPH density diffusion (0: off)
  std::string density_diffusion_form = "laplacian";  // laplacian | corrected (momentum.hpp)
  double tensile_correction = 0.0;  // epsilon of Monaghan's artificial stress (0: off)
  double shifting = 0.1;  // particle shifting coefficient A, 0.01 in 3D (0: off; particle_shifting.hpp)
  std::string shifting_correction = "per_piece_angular";  // | none (particle_shifting.hpp)

  friend bool operator==(const DiscretizationParams&, const DiscretizationParams&) = default;
};

// Free-surface detection and interface reconstruction (paper sections 2.1-2.2).
struct SurfaceCaseParams {
  std::string model = "zhang2010";     // zhang2010 | none (no detection, plain summation)
  std::string detection = "per_step";  // per_step | per_evaluation (simulation.hpp)
  double detection_radius = 1.3;       // r / h of the coverage circle (2D) or sphere (3D)
  std::string reconstruction = "least_squares";  // least_squares | paper | high_order
  std::string momentum_correction = "per_piece_angular";  // | per_piece | none
  std::string delta = "patch";  // patch | spacing (1/dx, Eq 7)
  std::string frame = "guarded";  // 3D fit frame: guarded | paper (z' from O', Eq 24)
  friend bool operator==(const SurfaceCaseParams&, const SurfaceCaseParams&) = default;
};

// The relaxation pass of fill = "relaxed" (relax.hpp).
struct RelaxParams {
  std::int64_t packing_sweeps = 300;  // shifting sweeps of the packing (body_fitted.hpp)
  std::int64_t packing_rings = 0;     // packed fill: layers held around the packed core
  double capillary_times = 1.0;  // at most, in capillary times sqrt(rho R^3 / sigma); 0: none
  double damping = 0.02;        // velocities times (1 - damping) after each step
  double tolerance = 0.01;      // stop when the largest speed is below this x capillary speed
  friend bool operator==(const RelaxParams&, const RelaxParams&) = default;
};

struct TimeParams {
  double end = 0.0;                    // simulated seconds
  double cfl = 0.25;                   // dt <= cfl h / c
  double viscous = 0.25;               // dt <= viscous h^2 / nu
  double surface_tension_limit = 0.25; // dt <= coef sqrt(rho h^3 / (2 pi sigma))
  long max_steps = 0;                  // 0: unlimited
  // fixed: the three limits above, once (the paper's); adaptive: also the two limits of the
  // flow, dt <= cfl h / (c + max |v|) and dt <= force sqrt(h / max |a|), at every step.
  std::string step_control = "fixed";
  double force = 0.25;                 // coefficient of the acceleration limit (adaptive)
  double dt_min = 0.0;                 // s: a step below it stops the run (0: no floor)

  friend bool operator==(const TimeParams&, const TimeParams&) = default;
};

struct BodySpec {
  std::string shape;                      // circle, ellipse, rectangle, sphere, ellipsoid, box
  std::vector<double> center;             // dimension components
  double radius = 0.0;                    // circle, sphere
  std::vector<double> semi_axes;          // ellipse, ellipsoid
  std::vector<double> size;               // rectangle, box (full side lengths)
  std::vector<double> velocity;           // dimension components
  std::vector<double> angular_velocity;   // 1 component in 2D, 3 in 3D, rad/s about center
  double strain_rate = 0.0;               // 1/s: v += s (x, -y) in 2D, s (x, -y/2, -z/2) in 3D
  std::string fill = "packed";  // packed (relaxed in 3D) | relaxed (layers) | lattice (fill.hpp)
  std::string initial_pressure = "laplace";  // laplace | zero (relaxed fill only)

  friend bool operator==(const BodySpec&, const BodySpec&) = default;
};

// The box the particles must stay in (numerical-fault guard); both corners zero: no box.
struct DomainParams {
  std::vector<double> box_min;  // dimension components, m
  std::vector<double> box_max;
  bool has_box() const;
  friend bool operator==(const DomainParams&, const DomainParams&) = default;
};

struct OutputParams {
  double every = 1.0e-4;                  // simulated seconds between frames
  std::vector<std::string> formats = {"vtu", "png"};  // vtu, png, csv
  int diagnostics_every = 1;              // steps between diagnostics.csv rows
  double checkpoint_every = 0.0;          // simulated seconds between checkpoints (0: none)
  int checkpoint_keep = 3;                // checkpoints kept, newest first

  friend bool operator==(const OutputParams&, const OutputParams&) = default;
};

// The named methods of the top-level key `method`: meniscus (the defaults above) and zhang2010
// (the reference paper's method as printed: summation density with Shepard on the surface, the
// plain viscous gradient, no shifting, detection at every evaluation, the 3-point Lagrange fit in
// 2D and the paper's MLS frame in 3D, delta = 1/dx, Eq 7 uncorrected, the lattice fill).
inline constexpr const char* kDefaultMethod = "meniscus";
inline constexpr const char* kPaperMethod = "zhang2010";

struct Case {
  std::string source;  // the file it came from, or "<built-in default>"
  std::string name;
  int dimension = 2;
  std::string method = kDefaultMethod;  // meniscus | zhang2010 (apply_method_preset)
  FluidParams fluid;
  DiscretizationParams discretization;
  SurfaceCaseParams surface;
  TimeParams time;
  RelaxParams relax;
  std::vector<BodySpec> bodies;
  DomainParams domain;
  OutputParams output;

  double smoothing_length() const { return discretization.spacing * discretization.smoothing_ratio; }
  bool wants(const std::string& format) const;

  // Field by field, `source` included (the round trip of resolved_case_toml is tested with it).
  friend bool operator==(const Case&, const Case&) = default;
};

// Sets every choice of the method (discretization, surface, body fills, relaxation) to the values
// of the named method c.method, leaving physics, geometry, resolution, time and output alone.
// The case reader applies it before the keys a file or --set gives, which then override it.
void apply_method_preset(Case& c);

}  // namespace meniscus
