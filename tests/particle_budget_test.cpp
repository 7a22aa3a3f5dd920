// The particle budget: the count estimate against real fills, the bytes per particle against
// the engine, refusals naming the key, the count and the memory (instantly, even for absurd
// spacings), and through the command line: exit 3 and no output folder.
#include "meniscus/setup/particle_budget.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../app/exit_codes.hpp"
#include "cli_test_support.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/setup/body_fitted.hpp"
#include "meniscus/setup/fill.hpp"
#include "meniscus/setup/shapes.hpp"
#include "meniscus/sim/simulation.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;

double estimate(const Case& c) { return std::pow(10.0, log10_particle_estimate(c)); }

std::size_t fill_count(const Case& c) {
  return c.dimension == 2 ? fill_bodies<2>(c).size() : fill_bodies<3>(c).size();
}

TEST(ParticleBudget, EstimateAgainstFillsOfShippedCases) {
  // fill_bodies itself. Packing sweeps only move particles, and relaxed boxes keep the lattice
  // (then solve masses): both left out to keep this quick, the counts are the same.
  for (const char* name : {"square_drop_2d", "oscillating_drop_2d", "oscillating_drop_2d_3224",
                           "collision_head_on_2d", "oscillating_drop_3d", "cube_drop_3d",
                           "collision_head_on_3d"}) {
    SCOPED_TRACE(name);
    const std::string file = std::string(name) + ".toml";
    const Case c =
        testing::read_shipped_case(file, {"relax.packing_sweeps=0", "body[0].fill=lattice"});
    const Case as_shipped = testing::read_shipped_case(file);
    // Layers (relaxed circles and spheres) count differently from the lattice: fill those as
    // shipped.
    const bool layered = as_shipped.bodies[0].fill == "relaxed" &&
                         as_shipped.bodies[0].shape != "rectangle" &&
                         as_shipped.bodies[0].shape != "box";
    const double n = static_cast<double>(fill_count(layered ? as_shipped : c));
    EXPECT_GE(estimate(c), n);
    EXPECT_LE(estimate(c), 1.1 * n);
  }
}

BodySpec body(int dim, const std::string& shape, const std::vector<double>& extent,
              const std::string& fill) {
  BodySpec b;
  b.shape = shape;
  b.fill = fill;
  b.center.assign(dim, 0.0);
  b.velocity.assign(dim, 0.0);
  b.angular_velocity.assign(dim == 2 ? 1 : 3, 0.0);
  if (shape == "circle" || shape == "sphere") b.radius = 0.5 * extent[0];
  if (shape == "ellipse" || shape == "ellipsoid") {
    for (double e : extent) b.semi_axes.push_back(0.5 * e);
  }
  if (shape == "rectangle" || shape == "box") b.size = extent;
  return b;
}

Case case_of(int dim, std::vector<BodySpec> bodies) {
  Case c;
  c.source = "test";
  c.dimension = dim;
  c.fluid.density = 1000.0;
  c.discretization.spacing = 1.0;  // extents below in spacings
  c.bodies = std::move(bodies);
  return c;
}

// The fill's count of one body by its rules (setup/fill.hpp, body_fitted.hpp), without the
// packing sweeps and mass solve that do not change it.
template <int Dim>
std::size_t rule_count(const BodySpec& b) {
  const auto shape = Shape<Dim>::from_body(b, 1.0);
  if (b.fill == "relaxed" && shape.kind() == ShapeKind::kEllipsoid) {
    return layered_points(shape, 1.0).size();
  }
  return count_lattice_points(shape, 1.0);
}

TEST(ParticleBudget, EstimateAgainstFillRulesAcrossShapesAndSizes) {
  // Bodies 6 to 60 spacings across, every shape and fill: from 1.6 % below the fill to
  // (1 + 1/n)^dim above it, n the smallest extent in spacings (particle_budget.hpp).
  int checked = 0;
  for (const double e : {6.3, 7.5, 9.7, 12.5, 13.5, 16.2, 20.5, 33.3, 47.6, 60.0}) {
    for (const std::string fill : {"lattice", "relaxed"}) {
      for (const auto& [shape, extent] : std::vector<std::pair<std::string, std::vector<double>>>{
               {"circle", {e}}, {"ellipse", {e, 1.37 * e}}, {"rectangle", {e, 1.5 * e + 0.3}}}) {
        SCOPED_TRACE(shape + " " + fill + " " + std::to_string(e));
        const BodySpec b = body(2, shape, extent, fill);
        const double n = static_cast<double>(rule_count<2>(b));
        const double est = estimate(case_of(2, {b}));
        EXPECT_GE(est, 0.984 * n);
        EXPECT_LE(est, std::pow(1.0 + 1.0 / e, 2) * 1.011 * n);
        ++checked;
      }
      if (e > 35.0) continue;  // 3D: a few seconds of lattice walking beyond
      for (const auto& [shape, extent] : std::vector<std::pair<std::string, std::vector<double>>>{
               {"sphere", {e}}, {"ellipsoid", {e, 1.21 * e, 1.4 * e}}, {"box", {e, e + 0.5, 1.3 * e}}}) {
        SCOPED_TRACE(shape + " " + fill + " " + std::to_string(e));
        const BodySpec b = body(3, shape, extent, fill);
        const double n = static_cast<double>(rule_count<3>(b));
        const double est = estimate(case_of(3, {b}));
        EXPECT_GE(est, n);
        EXPECT_LE(est, std::pow(1.0 + 1.0 / e, 3) * n);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 10 * 2 * 3 + 8 * 2 * 3);
}

TEST(ParticleBudget, EstimateSumsBodiesAndCountsThinOnesAsOneLayer) {
  const BodySpec a = body(2, "rectangle", {10.0, 20.0}, "lattice");
  const BodySpec b = body(2, "rectangle", {0.6, 40.0}, "lattice");  // one column of 40
  EXPECT_NEAR(estimate(case_of(2, {a})), 10.5 * 20.5, 1e-9);
  EXPECT_NEAR(estimate(case_of(2, {b})), 1.5 * 40.5, 1e-9);
  EXPECT_GE(estimate(case_of(2, {b})), static_cast<double>(rule_count<2>(b)));
  EXPECT_NEAR(estimate(case_of(2, {a, b})), 10.5 * 20.5 + 1.5 * 40.5, 1e-9);
}

TEST(ParticleBudget, BytesPerParticleCoverTheEngine) {
  // Simulation::bytes() after two steps, as summary.json reports it, at or below the figure
  // (frames left out: the engine alone), for small bodies and wider neighbour reaches.
  struct Variant {
    int dim;
    std::vector<std::string> sets;
  };
  const std::vector<Variant> variants = {
      {2, {}},
      {2, {"discretization.smoothing_ratio=2"}},
      {2, {"surface.detection_radius=1.5"}},
      {3, {}},
      {3, {"discretization.smoothing_ratio=1.5"}},
      {3, {"surface.detection_radius=1.3"}},
  };
  for (const auto& v : variants) {
    std::string text = v.dim == 2 ? R"(name = "b"
dimension = 2
[fluid]
density = 1000.0
sound_speed = 20.0
surface_tension = 0.5
[discretization]
spacing = 2.5e-4
[time]
end = 1.0
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 2.0e-3
fill = "lattice"
[output]
formats = []
)"
                                  : R"(name = "b"
dimension = 3
[fluid]
density = 1000.0
sound_speed = 20.0
surface_tension = 0.5
[discretization]
spacing = 2.5e-4
[time]
end = 1.0
[[body]]
shape = "sphere"
center = [0.0, 0.0, 0.0]
radius = 1.25e-3
fill = "lattice"
[output]
formats = []
)";
    const Case c = read_case_text(text, "budget", v.sets);
    SCOPED_TRACE(std::to_string(v.dim) + "D " + (v.sets.empty() ? "" : v.sets[0]));
    double engine = 0.0;
    if (v.dim == 2) {
      Simulation<2> sim(c, fill_bodies<2>(c));
      sim.step();
      sim.step();
      engine = static_cast<double>(sim.bytes()) / static_cast<double>(sim.particles().owned);
    } else {
      Simulation<3> sim(c, fill_bodies<3>(c));
      sim.step();
      sim.step();
      engine = static_cast<double>(sim.bytes()) / static_cast<double>(sim.particles().owned);
    }
    EXPECT_LE(engine, bytes_per_particle(c));
    EXPECT_GE(engine, 0.3 * bytes_per_particle(c));  // a figure, not a wild guess
  }
}

constexpr const char* kCircleCase = R"(name = "t"
dimension = 2
[fluid]
density = 1000.0
sound_speed = 20.0
[discretization]
spacing = 2.5e-4
[time]
end = 0.01
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 2e-3
[output]
formats = ["vtu"]
)";

TEST(ParticleBudget, RefusedAgainstTheMemoryGiven) {
  // Circle of radius 2e-3 at 1e-6: pi/4 (4000.5)^2 = 1.257e7 particles, 1050 B each with VTU
  // frames: 12.3 GiB.
  Case c = read_case_text(kCircleCase, "budget.toml");
  c.discretization.spacing = 1e-6;
  const double need = estimate(c) * bytes_per_particle(c);
  EXPECT_NEAR(estimate(c), 1.2570e7, 1e3);
  EXPECT_NO_THROW(check_particle_budget(c, 1.01 * need));
  EXPECT_NO_THROW(check_particle_budget(c, 0.0));  // memory unknown: only the index limit
  try {
    check_particle_budget(c, 0.99 * need);
    FAIL() << "not refused";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "discretization.spacing");
    const std::string reason = e.reason();
    for (const char* part : {"1.26e+07 particles", "spacing 1e-06 m", "about 14.3 GiB", "GiB available",
                             "larger spacing"}) {
      EXPECT_NE(reason.find(part), std::string::npos) << part << " in: " << reason;
    }
  }
}

TEST(ParticleBudget, RefusedBeyondThe32BitIndices) {
  Case c = read_case_text(kCircleCase, "budget.toml");
  c.discretization.spacing = 2.5e-8;  // pi/4 160000.5^2 = 2.01e10 particles
  try {
    check_particle_budget(c, 1e300);  // as if memory were no limit
    FAIL() << "not refused";
  } catch (const CaseError& e) {
    EXPECT_NE(e.reason().find("2.01e+10 particles"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("32-bit"), std::string::npos) << e.reason();
  }
  c.discretization.spacing = 4e-8;  // 7.85e9: still too many
  EXPECT_THROW(check_particle_budget(c, 1e300), CaseError);
  c.discretization.spacing = 1e-7;  // 1.26e9: fits the indices
  EXPECT_NO_THROW(check_particle_budget(c, 1e300));
}

TEST(ParticleBudget, TinySpacingRefusedInstantlyByTheReader) {
  // Read as a case file is read: the machine's memory, the message naming key, count and GiB.
  for (const char* spacing : {"1e-7", "1e-300", "5e-324"}) {
    SCOPED_TRACE(spacing);
    const auto start = std::chrono::steady_clock::now();
    try {
      read_case_text(kCircleCase, "budget.toml",
                     {std::string("discretization.spacing=") + spacing});
      FAIL() << "not refused";
    } catch (const CaseError& e) {
      EXPECT_EQ(e.file(), "budget.toml");
      EXPECT_EQ(e.key(), "discretization.spacing");
      EXPECT_NE(e.reason().find(" particles at spacing "), std::string::npos) << e.reason();
      EXPECT_NE(e.reason().find(" GiB"), std::string::npos) << e.reason();
      EXPECT_EQ(e.reason().find("inf"), std::string::npos) << e.reason();
      EXPECT_EQ(e.reason().find("nan"), std::string::npos) << e.reason();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
  }
  try {
    read_case_text(kCircleCase, "budget.toml", {"discretization.spacing=1e-300"});
  } catch (const CaseError& e) {
    // pi/4 (4e297)^2 particles, 1218 B each.
    EXPECT_NE(e.reason().find("about 1.26e+595 particles"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("about 1.43e+589 GiB"), std::string::npos) << e.reason();
  }
}

TEST(ParticleBudget, OverlapCheckAfterTheBudget) {
  // Two overlapping circles at an absurd spacing: refused on the count, not after walking a
  // lattice of 1e595 points looking for the overlap.
  const std::string text = std::string(kCircleCase) +
                           "[[body]]\nshape = \"circle\"\ncenter = [1e-3, 0.0]\nradius = 2e-3\n";
  const auto start = std::chrono::steady_clock::now();
  try {
    read_case_text(text, "budget.toml", {"discretization.spacing=1e-300"});
    FAIL() << "not refused";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "discretization.spacing") << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
}

TEST(ParticleBudget, AvailableMemoryIsPlausible) {
  const double available = available_memory_bytes();
  const double physical = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                          static_cast<double>(::sysconf(_SC_PAGESIZE));
  EXPECT_GT(available, 16.0 * (1 << 20));
  EXPECT_LE(available, physical);
}

TEST(ParticleBudget, CommandLineExit3AndNoOutputFolder) {
  const fs::path dir = fs::temp_directory_path() / ("meniscus_budget_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const auto o = cli_test::run_meniscus("run --out " + cli_test::shell_quote(out.string()) +
                                        " --set discretization.spacing=1e-7");
  EXPECT_EQ(o.exit_code, kExitBadCase) << o.output;
  for (const char* part : {"discretization.spacing", "<built-in default: square_drop_2d>",
                           "particles at spacing 1e-07 m", " GiB"}) {
    EXPECT_NE(o.output.find(part), std::string::npos) << part << " in: " << o.output;
  }
  EXPECT_FALSE(fs::exists(out)) << "output folder created for a refused case";
  const auto check = cli_test::run_meniscus("check " +
                                            cli_test::shell_quote((fs::path(MENISCUS_SOURCE_DIR) /
                                                                   "cases" / "cube_drop_3d.toml")
                                                                      .string()) +
                                            " --set discretization.spacing=1e-300");
  EXPECT_EQ(check.exit_code, kExitBadCase) << check.output;
  EXPECT_NE(check.output.find("GiB"), std::string::npos) << check.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace meniscus
