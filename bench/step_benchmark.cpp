// Cost of one full time step (predictor + corrector: two evaluations of density, pressure,
// viscous stress, momentum and XSPH, plus the neighbour-list rebuild) and of the neighbour-list
// build alone, for a square (2D) or cube (3D) block of water of about 1e3 to 1e6 particles.
//
// step/*: the bare engine, [surface] model = "none". step_surface/*: the same step with the
// free-surface treatment on (model = "zhang2010", paper reconstruction, no surface tension):
// detection and reconstruction at each of the two evaluations, Eq 2's Shepard density on surface
// particles. After its timed loop, step_surface times 2 x (detect + reconstruct) alone on the
// simulation's own state and lists (steady_clock, best of a few), reported as
// surface_ns_per_particle_step (the rest of the step is ns_per_particle_step minus that), with
// surface_particles (surface flags at the end of the timed loop) and shepard_sweeps (Eq 2
// fixed-point sweeps of each step's last evaluation, averaged).
//
// Reported per run: items_per_second = particle-steps per second of wall time, and the counters
//   particles, threads, ns_per_particle_step, bytes_per_particle (Simulation::bytes() /
//   particles) and neighbours_per_particle (mean neighbour-list row length, averaged over the
//   timed steps).
// Set-up (filling, constructing the Simulation, warm-up steps) is outside the timed loop, and
// so is the return to the warm-up state every kStepsPerRestart steps.
// scripts/benchmark.sh runs this program and turns its JSON output into docs/performance.md's
// table.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/sim/simulation.hpp"
#include "meniscus/surface/free_surface.hpp"

namespace meniscus {
namespace {

constexpr double kSpacing = 2.5e-4;  // m, as in the paper's drops
constexpr int kWarmUpSteps = 2;      // the first steps grow the neighbour buffers
// The block evolves (it spreads under its random velocities and the free surface), and with
// it the neighbour count; to time every configuration on the same state, the timed loop goes
// back to the state after the warm-up every this many steps, untimed.
constexpr int kStepsPerRestart = 20;
constexpr double kVelocityAmplitude = 0.05;  // m/s per component: well below c = 20 m/s
constexpr std::uint64_t kSeed = 20240611;

const std::vector<std::int64_t> kNominalCounts = {1'000, 10'000, 100'000, 1'000'000};

// Particles per side of a block holding about `n` particles.
template <int Dim>
int side_for(std::int64_t n) {
  return static_cast<int>(std::lround(std::pow(static_cast<double>(n), 1.0 / Dim)));
}

// A block of water `side` spacings wide, h = dx, no surface tension; the lattice fill puts
// exactly side^Dim particles in it (see fill.hpp). `surface_model`: [surface] model.
template <int Dim>
Case block_case(int side, const char* surface_model = "none") {
  const double size = side * kSpacing;
  const std::string centre = Dim == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
  const std::string extent = Dim == 2 ? fmt::format("[{0:.17g}, {0:.17g}]", size)
                                      : fmt::format("[{0:.17g}, {0:.17g}, {0:.17g}]", size);
  const std::string toml =
      fmt::format(R"(
name = "bench_block_{dim}d"
dimension = {dim}
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
surface_tension = 0.0
[discretization]
spacing = {dx:.17g}
smoothing_ratio = 1.0
xsph_epsilon = 0.5
shifting = 0.0
[surface]
model = "{model}"
[time]
end = 1.0
[[body]]
shape = "{shape}"
center = {centre}
size = {extent}
fill = "lattice"
[output]
formats = []
)",
                  fmt::arg("dim", Dim), fmt::arg("dx", kSpacing),
                  fmt::arg("shape", Dim == 2 ? "rectangle" : "box"), fmt::arg("centre", centre),
                  fmt::arg("extent", extent), fmt::arg("model", surface_model));
  return read_case_text(toml, fmt::format("<step_benchmark {}d, side {}>", Dim, side));
}

// The filled block with a random velocity field (fixed seed), so that the velocity
// differences in the viscous and XSPH pair sums are not all zero.
template <int Dim>
ParticleStore<Dim> stirred_block(const Case& c) {
  ParticleStore<Dim> store = fill_bodies<Dim>(c);
  std::mt19937_64 random(kSeed);
  std::uniform_real_distribution<double> component(-kVelocityAmplitude, kVelocityAmplitude);
  for (auto& v : store.velocity) {
    for (int d = 0; d < Dim; ++d) v[d] = component(random);
  }
  return store;
}

void set_rate_counters(benchmark::State& state, std::size_t particles, int threads) {
  const auto n = static_cast<double>(particles);
  state.counters["particles"] = n;
  state.counters["threads"] = threads;
  // A rate, inverted: wall seconds per (particles * iterations * 1e-9), i.e. ns per particle.
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(particles) * state.iterations());
}

// Wall seconds of 2 x (detect + reconstruct), what one step spends in the surface treatment,
// on a copy of `sim`'s state and its lists: the best of `repeats` after one warm-up.
template <int Dim>
double surface_seconds_per_step(const Simulation<Dim>& sim, int repeats) {
  ParticleStore<Dim> store = sim.particles();
  FreeSurface<Dim> surface(sim.surface()->params());
  surface.detect(store, sim.cells());
  surface.reconstruct(store, sim.cells());
  double best = 1e300;
  for (int k = 0; k < repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    for (int evaluation = 0; evaluation < 2; ++evaluation) {
      surface.detect(store, sim.cells());
      surface.reconstruct(store, sim.cells());
    }
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    best = std::min(best, took.count());
  }
  return best;
}

template <int Dim, bool Surface>
void step_benchmark(benchmark::State& state) {
  const int side = side_for<Dim>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  const Case c = block_case<Dim>(side, Surface ? "zhang2010" : "none");
  Simulation<Dim> sim(c, stirred_block<Dim>(c));
  for (int k = 0; k < kWarmUpSteps; ++k) sim.step();
  const ParticleStore<Dim> start = sim.particles();

  int steps_since_restart = 0;
  double pairs = 0.0;   // summed over the timed steps
  double sweeps = 0.0;  // Eq 2 fixed-point sweeps of the corrector's evaluation, summed
  for (auto _ : state) {
    if (steps_since_restart == kStepsPerRestart) {
      state.PauseTiming();
      sim.particles() = start;
      sim.refresh();
      steps_since_restart = 0;
      state.ResumeTiming();
    }
    sim.step();
    ++steps_since_restart;
    pairs += static_cast<double>(sim.cells().total_pairs());
    sweeps += sim.density_workspace().last_iterations;
  }

  const std::size_t particles = sim.particles().owned;
  set_rate_counters(state, particles, threads);
  state.counters["neighbours_per_particle"] =
      pairs / static_cast<double>(state.iterations()) / static_cast<double>(particles);
  state.counters["bytes_per_particle"] =
      static_cast<double>(sim.bytes()) / static_cast<double>(particles);
  if (Surface) {
    std::size_t on_surface = 0;
    for (std::size_t i = 0; i < particles; ++i) on_surface += sim.particles().surface[i];
    const double surface_ns = 1e9 * surface_seconds_per_step(sim, particles >= 50'000 ? 3 : 5) /
                              static_cast<double>(particles);
    state.counters["surface_particles"] = static_cast<double>(on_surface);
    state.counters["shepard_sweeps"] = sweeps / static_cast<double>(state.iterations());
    state.counters["surface_ns_per_particle_step"] = surface_ns;
  }
}

template <int Dim>
void neighbour_build_benchmark(benchmark::State& state) {
  const int side = side_for<Dim>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  const Case c = block_case<Dim>(side);
  const ParticleStore<Dim> store = fill_bodies<Dim>(c);
  // The radius Simulation builds with: kernel support plus skin.
  const double radius =
      CubicSpline<Dim>::kSupport * c.smoothing_length() * (1.0 + Simulation<Dim>::kSkin);
  CellList<Dim> cells;
  cells.build(store.position, store.owned, radius);  // warm-up: grows the row buffers

  for (auto _ : state) {
    cells.build(store.position, store.owned, radius);
    benchmark::DoNotOptimize(cells.total_pairs());
  }

  set_rate_counters(state, store.owned, threads);
  state.counters["neighbours_per_particle"] =
      static_cast<double>(cells.total_pairs()) / static_cast<double>(store.owned);
  state.counters["bytes_per_particle"] =
      static_cast<double>(cells.bytes()) / static_cast<double>(store.owned);
}

// Timing settings chosen so that all configurations, three repetitions each, take a few
// minutes on a 2-core machine: a fixed iteration count where one step takes a second or more.
void configure(benchmark::internal::Benchmark* b, int dim, std::int64_t n, bool step) {
  b->Unit(benchmark::kMillisecond)->UseRealTime();
  if (step && n >= 1'000'000) {
    b->Iterations(dim == 3 ? 3 : 5);
  } else if (step && n >= 100'000) {
    b->MinTime(dim == 3 ? 1.0 : 0.5);
  } else {
    b->MinTime(0.3);
  }
}

template <int Dim>
void register_all() {
  for (const std::int64_t n : kNominalCounts) {
    for (const std::int64_t threads : {1, 2}) {
      auto* b = benchmark::RegisterBenchmark(fmt::format("step/{}d", Dim).c_str(),
                                             step_benchmark<Dim, false>);
      b->Args({n, threads})->ArgNames({"n", "threads"});
      configure(b, Dim, n, true);
    }
  }
  // The surface treatment on, 1 thread: 1e4 and 1e5 (and 1e6 in 2D, a few seconds).
  for (const std::int64_t n : kNominalCounts) {
    if (n < 10'000 || (Dim == 3 && n > 100'000)) continue;
    auto* b = benchmark::RegisterBenchmark(fmt::format("step_surface/{}d", Dim).c_str(),
                                           step_benchmark<Dim, true>);
    b->Args({n, 1})->ArgNames({"n", "threads"});
    b->Unit(benchmark::kMillisecond)->UseRealTime();
    if (n >= 100'000 && (Dim == 3 || n >= 1'000'000)) {
      b->Iterations(3);  // 1.3 to 1.5 s per step
    } else {
      b->MinTime(0.5);
    }
  }
  for (const std::int64_t n : kNominalCounts) {
    auto* b = benchmark::RegisterBenchmark(fmt::format("neighbour_build/{}d", Dim).c_str(),
                                           neighbour_build_benchmark<Dim>);
    b->Args({n, 1})->ArgNames({"n", "threads"});
    configure(b, Dim, n, false);
  }
}

}  // namespace
}  // namespace meniscus

int main(int argc, char** argv) {
  meniscus::register_all<2>();
  meniscus::register_all<3>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
