// Cost of the free-surface treatment alone (Zhang 2010 sections 2.1-2.2): FreeSurface::detect
// (coverage test) and FreeSurface::reconstruct (local frame, interface fit, normal and
// curvature; kPaper and kHighOrder), in 2D and 3D, at about 1e4, 1e5 and 1e6 particles.
//
// Inputs: the lattice fill (dx = 2.5e-4 m, h = dx, detection radius r = h, the case default) of
//   block: a square (2D) or cube (3D), sides 100, 316, 1000 / 22, 46, 100 spacings;
//   ball:  a disc (2D) or ball (3D) of the same nominal particle count, which has more surface
//          per particle;
// with every position moved by a uniform random offset in [-jitter, +jitter] dx per component
// (fixed seed; jitter 5 % by default, 0 % as a reference at 1e5), so that the coverage
// pre-filter and the fits see a disordered neighbourhood, not the lattice's exact symmetries.
// Neighbour lists as a simulation builds them: surface_search_radius() * 1.04 (2.08 h); in 3D
// reconstruct() adds its own surface-only list for the 3h (4h) fit reach, inside the timing.
//
// Reported per run: counters particles, surface_particles, threads, jitter_pct,
// ns_per_particle (wall time / all particles), ns_per_surface_particle (wall time / surface
// particles); for detect also exact_test_fraction, the share of particles the coverage
// pre-filter does not prove covered (surface ones included), which then take the exact test
// (the arc sweep in 2D, the O(Na^2) rim test in 3D).
// reconstruct's input (the surface flags and detection directions) is restored,
// untimed, before each call, as the simulation calls it right after detect.
// scripts/benchmark.sh runs this program and prints its table (docs/performance.md).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/surface/arc_coverage.hpp"
#include "meniscus/surface/free_surface.hpp"
#include "meniscus/surface/sphere_coverage.hpp"

namespace meniscus {
namespace {

constexpr double kSpacing = 2.5e-4;  // m, as in the paper's drops (h = dx)
constexpr double kSkin = 0.04;       // list radius = surface_search_radius * (1 + kSkin)
constexpr std::uint64_t kSeed = 20240612;

enum ShapeKind : std::int64_t { kBlock = 0, kBall = 1 };
enum Operation { kDetect, kReconstructPaper, kReconstructHighOrder };

const std::vector<std::int64_t> kNominalCounts = {10'000, 100'000, 1'000'000};

template <int Dim>
Case shape_case(std::int64_t n, ShapeKind shape) {
  const double nd = static_cast<double>(n);
  std::string body;
  if (shape == kBlock) {
    const int side = static_cast<int>(std::lround(std::pow(nd, 1.0 / Dim)));
    const double size = side * kSpacing;
    body = Dim == 2 ? fmt::format("shape = \"rectangle\"\nsize = [{0:.17g}, {0:.17g}]", size)
                    : fmt::format("shape = \"box\"\nsize = [{0:.17g}, {0:.17g}, {0:.17g}]", size);
  } else {
    // pi R^2 = n dx^2, 4/3 pi R^3 = n dx^3.
    const double radius = Dim == 2 ? kSpacing * std::sqrt(nd / std::numbers::pi)
                                   : kSpacing * std::cbrt(3.0 * nd / (4.0 * std::numbers::pi));
    body = fmt::format("shape = \"{}\"\nradius = {:.17g}", Dim == 2 ? "circle" : "sphere", radius);
  }
  const char* centre = Dim == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
  const std::string toml = fmt::format(R"(
name = "bench_surface_{dim}d"
dimension = {dim}
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
surface_tension = 0.0
[discretization]
spacing = {dx:.17g}
smoothing_ratio = 1.0
[time]
end = 1.0
[[body]]
center = {centre}
{body}
fill = "lattice"
[output]
formats = []
)",
                                       fmt::arg("dim", Dim), fmt::arg("dx", kSpacing),
                                       fmt::arg("centre", centre), fmt::arg("body", body));
  return read_case_text(toml, fmt::format("<surface_benchmark {}d, n {}>", Dim, n));
}

// A filled shape, jittered, its neighbour lists and the detection result (the input of
// reconstruct). The last one made is kept: benchmarks on the same input run one after another.
template <int Dim>
struct Input {
  std::int64_t n = 0;
  ShapeKind shape = kBlock;
  std::int64_t jitter_pct = 0;
  SurfaceParams params;
  ParticleStore<Dim> store;
  CellList<Dim> cells;
  std::vector<std::uint8_t> surface;  // detection result
  std::vector<Vec<Dim>> normal;       // detection directions
  std::size_t surface_count = 0;
  double exact_test_fraction = 0.0;  // particles the pre-filter leaves to the exact test
};

// The pre-filter of FreeSurface<2>::detect (free_surface_2d.cpp), run alone to count the
// particles it does not certify.
inline double exact_test_fraction(const ParticleStore<2>& store, const CellList<2>& cells,
                                  double r) {
  const ArcCertificate certificate;
  std::size_t exact = 0;
  for (std::size_t i = 0; i < store.owned; ++i) {
    exact += certificate.covered(store.position, i, cells.neighbours(i), r) ? 0 : 1;
  }
  return static_cast<double>(exact) / static_cast<double>(store.owned);
}

// The pre-filter of FreeSurface<3>::detect (free_surface_3d.cpp, kCertificateFrequency = 4),
// run alone to count the particles it does not certify.
inline double exact_test_fraction(const ParticleStore<3>& store, const CellList<3>& cells,
                                  double r) {
  const CoverageCertificate certificate = CoverageCertificate::geodesic(4);
  SphereCoverageScratch scratch;
  std::size_t exact = 0;
  for (std::size_t i = 0; i < store.owned; ++i) {
    scratch.reserve(cells.neighbours(i).size());
    exact += sphere_coverage(store.position[i], cells.neighbours(i), store.position, r, scratch,
                             &certificate)
                     .certified
                 ? 0
                 : 1;
  }
  return static_cast<double>(exact) / static_cast<double>(store.owned);
}

template <int Dim>
const Input<Dim>& input(std::int64_t n, ShapeKind shape, std::int64_t jitter_pct) {
  static std::unique_ptr<Input<Dim>> cached;
  if (cached && cached->n == n && cached->shape == shape && cached->jitter_pct == jitter_pct) {
    return *cached;
  }
  cached.reset();  // free the previous one first: the 1e6 3D inputs hold ~0.6 GB each
  auto in = std::make_unique<Input<Dim>>();
  in->n = n;
  in->shape = shape;
  in->jitter_pct = jitter_pct;
  const Case c = shape_case<Dim>(n, shape);
  in->params =
      SurfaceParams{c.surface.detection_radius, Reconstruction::kPaper, c.smoothing_length()};
  in->store = fill_bodies<Dim>(c);
  std::mt19937_64 random(kSeed);
  const double amplitude = 0.01 * static_cast<double>(jitter_pct) * kSpacing;
  std::uniform_real_distribution<double> offset(-amplitude, amplitude);
  if (amplitude > 0.0) {
    for (auto& x : in->store.position) {
      for (int d = 0; d < Dim; ++d) x[d] += offset(random);
    }
  }
  const double radius = surface_search_radius<Dim>(in->params) * (1.0 + kSkin);
  in->cells.build(in->store.position, in->store.owned, radius);
  FreeSurface<Dim> detector(in->params);
  detector.detect(in->store, in->cells);
  in->surface = in->store.surface;
  in->normal = in->store.normal;
  for (std::size_t i = 0; i < in->store.owned; ++i) in->surface_count += in->surface[i];
  in->exact_test_fraction = exact_test_fraction(
      in->store, in->cells, in->params.detection_radius * in->params.smoothing_length);
  cached = std::move(in);
  return *cached;
}

template <int Dim, Operation Op>
void surface_benchmark(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const auto shape = static_cast<ShapeKind>(state.range(2));
  const std::int64_t jitter_pct = state.range(3);
  omp_set_num_threads(threads);
  const Input<Dim>& in = input<Dim>(n, shape, jitter_pct);
  ParticleStore<Dim> store = in.store;  // the cached input stays untouched
  SurfaceParams params = in.params;
  if (Op == kReconstructHighOrder) params.reconstruction = Reconstruction::kHighOrder;
  FreeSurface<Dim> surface(params);

  // Warm-up: grows the per-thread buffers (and checks that detection reproduces the input).
  if (Op == kDetect) {
    surface.detect(store, in.cells);
    if (store.surface != in.surface) state.SkipWithError("detection differs from the input");
  } else {
    surface.reconstruct(store, in.cells);
  }

  for (auto _ : state) {
    if (Op == kDetect) {
      surface.detect(store, in.cells);
    } else {
      state.PauseTiming();
      std::copy(in.normal.begin(), in.normal.end(), store.normal.begin());
      state.ResumeTiming();
      surface.reconstruct(store, in.cells);
    }
    benchmark::ClobberMemory();
  }

  const auto particles = static_cast<double>(store.owned);
  const auto on_surface = static_cast<double>(in.surface_count);
  const double iterations = static_cast<double>(state.iterations());
  state.counters["particles"] = particles;
  state.counters["surface_particles"] = on_surface;
  state.counters["threads"] = threads;
  state.counters["jitter_pct"] = static_cast<double>(jitter_pct);
  if (Op == kDetect) state.counters["exact_test_fraction"] = in.exact_test_fraction;
  state.counters["ns_per_particle"] = benchmark::Counter(
      particles * iterations * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_surface_particle"] = benchmark::Counter(
      on_surface * iterations * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(store.owned) * state.iterations());
}

const char* operation_name(Operation op) {
  switch (op) {
    case kDetect:
      return "detect";
    case kReconstructPaper:
      return "reconstruct_paper";
    case kReconstructHighOrder:
      return "reconstruct_high_order";
  }
  return "?";
}

template <int Dim, Operation Op>
void add(std::int64_t n, std::int64_t threads, ShapeKind shape, std::int64_t jitter_pct) {
  const std::string name =
      fmt::format("{}/{}d/{}", operation_name(Op), Dim, shape == kBlock ? "block" : "ball");
  auto* b = benchmark::RegisterBenchmark(name.c_str(), surface_benchmark<Dim, Op>);
  b->Args({n, threads, shape, jitter_pct})->ArgNames({"n", "threads", "shape", "jitter"});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
  // Whole program (3 repetitions) within about 4 minutes on 2 cores: a fixed, small iteration
  // count where one call takes 0.1 to 3 s (1e6 particles, except the 2D fits: ~2 ms).
  if (n >= 1'000'000 && (Dim == 3 || Op == kDetect)) {
    b->Iterations(Dim == 3 && Op != kReconstructPaper ? 1 : 3);
  } else {
    b->MinTime(0.2);
  }
}

template <int Dim>
void register_all() {
  for (const ShapeKind shape : {kBlock, kBall}) {
    for (const std::int64_t n : kNominalCounts) {
      std::vector<std::pair<std::int64_t, std::int64_t>> runs = {{1, 5}};  // threads, jitter
      if (n == 100'000) runs = {{1, 5}, {2, 5}};
      for (const auto& [threads, jitter] : runs) {
        add<Dim, kDetect>(n, threads, shape, jitter);
        add<Dim, kReconstructPaper>(n, threads, shape, jitter);
        add<Dim, kReconstructHighOrder>(n, threads, shape, jitter);
      }
      if (n == 100'000) {  // the unjittered lattice, for reference
        add<Dim, kDetect>(n, 1, shape, 0);
        add<Dim, kReconstructPaper>(n, 1, shape, 0);
        add<Dim, kReconstructHighOrder>(n, 1, shape, 0);
      }
    }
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
