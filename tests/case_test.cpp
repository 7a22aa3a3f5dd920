// Case reading: every shipped case file, defaults, the resolved-case round trip, --set
// overrides, and one test per class of bad input checking the CaseError's file, key and reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "meniscus/case/case_reader.hpp"
#include "meniscus/case/case_schema.hpp"
#include "shipped_cases.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;

const fs::path kCasesDir = testing::shipped_cases_dir();

std::vector<fs::path> case_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kCasesDir)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A small valid 2D case; tests append to or replace parts of it.
constexpr const char* kHead = R"(
name = "t"
dimension = 2
[fluid]
density = 1000.0
sound_speed = 20.0
[discretization]
spacing = 2.5e-4
[time]
end = 0.01
)";
constexpr const char* kCircle = R"(
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 2e-3
)";

std::string minimal_case() { return std::string(kHead) + kCircle; }

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the case";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Reads `text` expecting a CaseError with this key and a reason containing each fragment.
void expect_error(const std::string& text, const std::string& key,
                  const std::vector<std::string>& reason_fragments,
                  const std::vector<std::string>& overrides = {}) {
  try {
    read_case_text(text, "bad.toml", overrides);
    ADD_FAILURE() << "expected a CaseError for key " << key;
  } catch (const CaseError& e) {
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_EQ(e.key(), key) << e.what();
    for (const auto& fragment : reason_fragments) {
      EXPECT_NE(e.reason().find(fragment), std::string::npos)
          << "reason '" << e.reason() << "' lacks '" << fragment << "'";
    }
    EXPECT_EQ(std::string(e.what()), "bad.toml: " + key + ": " + e.reason());
  }
}

TEST(CaseFiles, EveryCaseFileReadsAndValidates) {
  const auto files = case_files();
  ASSERT_GE(files.size(), 10u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const Case c = read_case_file(file);
    EXPECT_EQ(c.name, file.stem().string()) << "the case name should match its file";
    EXPECT_EQ(c.source, file.string());
    EXPECT_GE(c.bodies.size(), 1u);
    EXPECT_GT(c.fluid.sound_speed, 0.0);
  }
}

TEST(CaseFiles, EveryBenchmarkHasItsFile) {
  for (const char* name :
       {"oscillating_drop_2d", "oscillating_drop_2d_3224", "oscillating_drop_2d_12878",
        "oscillating_drop_3d", "square_drop_2d", "cube_drop_3d", "collision_head_on_2d",
        "collision_off_center_2d", "collision_head_on_3d", "collision_off_center_3d"}) {
    EXPECT_TRUE(fs::exists(kCasesDir / (std::string(name) + ".toml"))) << name;
  }
}

TEST(CaseFiles, ResolvedTomlRoundTripsExactly) {
  for (const auto& file : case_files()) {
    SCOPED_TRACE(file.string());
    const Case c = read_case_file(file);
    const std::string text = resolved_case_toml(c);
    const Case back = read_case_text(text, c.source);
    EXPECT_EQ(back, c) << text;
    // A fixed point: writing the re-read case gives the same text.
    EXPECT_EQ(resolved_case_toml(back), text);
  }
}

TEST(CaseFiles, ReadsGeometryOfTheOscillatingDrop) {
  const Case c = read_case_file(kCasesDir / "oscillating_drop_2d.toml");
  ASSERT_EQ(c.bodies.size(), 1u);
  const auto& axes = c.bodies[0].semi_axes;
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_NEAR(axes[0] / axes[1], 1.1, 1e-12);          // aspect ratio
  EXPECT_NEAR(axes[0] * axes[1], 4e-3 * 4e-3, 1e-18);  // area of the circle R = 4 mm
  EXPECT_DOUBLE_EQ(c.fluid.surface_tension, 2.5);
}

TEST(CaseRoundTrip, AwkwardValuesSurvive) {
  std::string text = replace(minimal_case(), "name = \"t\"", R"(name = "quote \" back\\slash")");
  text = replace(text, "density = 1000.0", "density = 1000.0000000000001");
  text += "angular_velocity = -3.3333333333333335\nvelocity = [0.1, 0.30000000000000004]\n";
  text += "[output]\nformats = []\nevery = 1e-300\n";
  const Case c = read_case_text(text, "awkward.toml");
  EXPECT_EQ(c.name, "quote \" back\\slash");
  EXPECT_TRUE(c.output.formats.empty());
  const Case back = read_case_text(resolved_case_toml(c), "awkward.toml");
  EXPECT_EQ(back, c);
}

TEST(CaseRoundTrip, ThreeDimensionalRotation) {
  const Case c = read_case_text(std::string(R"(
name = "r"
dimension = 3
[fluid]
density = 1000
sound_speed = 20
[discretization]
spacing = 5e-4
[time]
end = 1
[[body]]
shape = "box"
center = [0, 0, 0]
size = [2e-3, 3e-3, 4e-3]
angular_velocity = [1, 2.5, -3]
)"),
                                "r.toml");
  EXPECT_EQ(c.bodies[0].angular_velocity, (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(read_case_text(resolved_case_toml(c), "r.toml"), c);
}

TEST(CaseDefaults, FilledInWhenAbsent) {
  const Case c = read_case_text(minimal_case(), "min.toml");
  EXPECT_EQ(c.source, "min.toml");
  EXPECT_DOUBLE_EQ(c.fluid.viscosity, 1e-3);
  EXPECT_DOUBLE_EQ(c.fluid.surface_tension, 0.0);
  EXPECT_DOUBLE_EQ(c.discretization.smoothing_ratio, 1.0);
  EXPECT_DOUBLE_EQ(c.discretization.xsph_epsilon, 0.5);
  EXPECT_EQ(c.discretization.reorder_every, 50);
  EXPECT_DOUBLE_EQ(c.time.cfl, 0.25);
  EXPECT_DOUBLE_EQ(c.time.viscous, 0.25);
  EXPECT_DOUBLE_EQ(c.time.surface_tension_limit, 0.25);
  EXPECT_EQ(c.time.max_steps, 0);
  EXPECT_DOUBLE_EQ(c.output.every, 1e-4);
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"vtu", "png"}));
  EXPECT_EQ(c.output.diagnostics_every, 1);
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].velocity, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(c.bodies[0].angular_velocity, (std::vector<double>{0.0}));
  EXPECT_EQ(c.bodies[0].fill, "packed");
  // The method's choices are Meniscus's (case.hpp), the same as a default-built Case.
  EXPECT_EQ(c.method, "meniscus");
  EXPECT_EQ(c.discretization.density, "continuity");
  EXPECT_EQ(c.discretization.density_diffusion, 0.1);
  EXPECT_EQ(c.surface.detection_radius, 1.3);
  EXPECT_EQ(c.surface.delta, "patch");
  EXPECT_EQ(c.relax.capillary_times, 1.0);
  const Case built;
  EXPECT_EQ(c.discretization.density, built.discretization.density);
  EXPECT_EQ(c.surface, built.surface);
  EXPECT_EQ(c.relax, built.relax);
  EXPECT_TRUE(c.wants("vtu"));
  EXPECT_FALSE(c.wants("csv"));
}

TEST(CaseDefaults, SchemaDefaultsAreTheDefaultBuiltCase) {
  // The reader takes an absent key's value from a default-built Case (with the method's
  // choices for its dimension): every default the schema shows must be that Case's own.
  Case built;
  built.bodies.resize(1);
  for (const auto& spec : case_schema()) {
    if (spec.presence != Presence::kDefault) continue;
    EXPECT_EQ(spec.get(built, 0), spec.default_value) << spec.path;
  }
}

TEST(CaseDefaults, IntegerAcceptedForFloat) {
  const Case c =
      read_case_text(replace(minimal_case(), "density = 1000.0", "density = 998"), "int.toml");
  EXPECT_DOUBLE_EQ(c.fluid.density, 998.0);
}

TEST(CaseDefaults, BuiltInDefaultIsTheSquareDrop) {
  const Case d = default_case();
  EXPECT_EQ(d.source, "<built-in default: square_drop_2d>");
  Case file = read_case_file(kCasesDir / "square_drop_2d.toml");
  file.source = d.source;
  EXPECT_EQ(d, file);
  EXPECT_EQ(d.name, "square_drop_2d");
  EXPECT_DOUBLE_EQ(default_case({"fluid.surface_tension=0.5"}).fluid.surface_tension, 0.5);
}

TEST(CaseDescribe, ListsEveryKeyWithDescriptionAndDefaults) {
  const Case c = read_case_text(minimal_case(), "min.toml");
  const std::string text = describe_case(c);
  for (const auto& spec : case_schema()) {
    if (spec.is_body_key()) {
      if (spec.applies_to("circle")) {
        EXPECT_NE(text.find("body[0]." + std::string(spec.name()) + " = "), std::string::npos)
            << spec.path;
      }
    } else {
      EXPECT_NE(text.find(spec.path + " = "), std::string::npos) << spec.path;
    }
  }
  EXPECT_NE(text.find("fluid.viscosity = 0.001"), std::string::npos) << text;
  EXPECT_NE(text.find("Pa s, dynamic viscosity"), std::string::npos) << text;
  EXPECT_NE(text.find("(default)"), std::string::npos);
  EXPECT_EQ(text.find("body[0].size"), std::string::npos) << "size does not apply to a circle";
  EXPECT_NE(describe_schema().find("fluid.density"), std::string::npos);
}

TEST(CaseSchema, TableIsConsistent) {
  for (const auto& spec : case_schema()) {
    SCOPED_TRACE(spec.path);
    EXPECT_FALSE(spec.description.empty());
    EXPECT_TRUE(spec.set != nullptr);
    EXPECT_TRUE(spec.get != nullptr);
    EXPECT_EQ(find_key_spec(spec.path), &spec);
    EXPECT_EQ(spec.presence == Presence::kShapeSpecific, !spec.shapes.empty());
  }
  // Body keys that depend on the shape come after it.
  EXPECT_EQ(case_schema().front().path, "name");
  EXPECT_EQ(shape_dimension("rectangle"), 2);
  EXPECT_EQ(shape_dimension("ellipsoid"), 3);
  EXPECT_EQ(toml_float_text(2.0), "2.0");
  EXPECT_EQ(toml_float_text(0.1), "0.1");
  EXPECT_EQ(toml_float_text(1e-300), "1e-300");
  EXPECT_EQ(toml_float_text(2e-4), "2e-4");
  EXPECT_EQ(toml_float_text(1e20), "1e20");
  EXPECT_EQ(toml_float_text(-1.5e-7), "-1.5e-7");
}

// ---- overrides

TEST(CaseOverride, SetsTableAndBodyKeys) {
  const Case c =
      read_case_text(minimal_case(), "o.toml",
                     {"fluid.surface_tension=0.75", "body.0.velocity=[0.5, 0]",
                      "body[0].radius = 1e-3", "output.formats=[\"csv\"]", "time.max_steps=10"});
  EXPECT_DOUBLE_EQ(c.fluid.surface_tension, 0.75);
  EXPECT_EQ(c.bodies[0].velocity, (std::vector<double>{0.5, 0.0}));
  EXPECT_DOUBLE_EQ(c.bodies[0].radius, 1e-3);
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"csv"}));
  EXPECT_EQ(c.time.max_steps, 10);
}

TEST(CaseOverride, BareWordIsAString) {
  const Case c = read_case_text(minimal_case(), "o.toml", {"name=other", "body[0].fill=lattice"});
  EXPECT_EQ(c.name, "other");
  EXPECT_EQ(c.bodies[0].fill, "lattice");
}

TEST(CaseOverride, OverridesGoThroughValidation) {
  // The value is checked like a file's, and the message says where it came from.
  expect_error(minimal_case(), "fluid.density", {"must be > 0 (got -5)", "--set"},
               {"fluid.density=-5"});
  expect_error(minimal_case(), "body[0].shape", {"must be one of", "\"blob\""},
               {"body.0.shape=blob"});
}

TEST(CaseOverride, UnknownKeyIsRefused) {
  expect_error(minimal_case(), "--set fluid.densty", {"unknown key", "fluid.density"},
               {"fluid.densty=1"});
  expect_error(minimal_case(), "--set fluid", {"unknown key"}, {"fluid=1"});
  expect_error(minimal_case(), "--set body.0.colour", {"unknown key"}, {"body.0.colour=1"});
  expect_error(minimal_case(), "--set fluid.density.x", {"unknown key"}, {"fluid.density.x=1"});
}

TEST(CaseOverride, MalformedKeyIsRefused) {
  expect_error(minimal_case(), "--set fluid..density", {"malformed key"}, {"fluid..density=1"});
  expect_error(minimal_case(), "--set body[0.radius", {"malformed key"}, {"body[0.radius=1"});
  expect_error(minimal_case(), "--set body.radius", {"need an index"}, {"body.radius=1"});
  expect_error(minimal_case(), "--set body[3].radius", {"no body[3]", "has 1 body"},
               {"body[3].radius=1"});
  expect_error(minimal_case(), "--set fluid.density", {"expected KEY=VALUE"}, {"fluid.density"});
}

TEST(CaseOverride, MalformedValueIsRefused) {
  expect_error(minimal_case(), "--set body.0.velocity", {"cannot parse value", "[1, 2"},
               {"body.0.velocity=[1, 2"});
  expect_error(minimal_case(), "--set fluid.density", {"empty value"}, {"fluid.density="});
  expect_error(minimal_case(), "--set name", {"cannot parse value"}, {"name=\"open"});
}

// ---- bad input, one class per test

TEST(CaseErrors, MalformedToml) {
  expect_error(std::string(kHead) + "[fluid\nx = 1\n", "(syntax)", {"line 11", "column"});
}

TEST(CaseErrors, UnknownKeyTopLevel) {
  expect_error(minimal_case() + "\n[extra]\nx = 1\n", "extra", {"unknown key"});
  expect_error("density = 3\n" + minimal_case(), "density",
               {"unknown key", "did you mean fluid.density?"});
}

TEST(CaseErrors, UnknownKeyInTable) {
  expect_error(replace(minimal_case(), "density = 1000.0", "densty = 1000.0"), "fluid.densty",
               {"unknown key", "did you mean fluid.density?"});
}

TEST(CaseErrors, RemovedSwitchIsAnUnknownKey) {
  // The switches that lost left the schema: a case that still sets one is refused by name
  // instead of running without it.
  expect_error(minimal_case() + "[surface]\nforce_onset = 0.1\n", "surface.force_onset",
               {"unknown key"});
  for (const char* line : {"shepard = \"lagged\"", "interface_offset = 0.5", "smoothing = 2",
                           "force_spread = \"kernel\"", "ambient_pressure = 10.0",
                           "ambient_curvature = -218.75", "patch_spacing_max = 1.14"}) {
    const std::string text(line);
    expect_error(minimal_case() + "[surface]\n" + text + "\n",
                 "surface." + text.substr(0, text.find(' ')), {"unknown key"});
  }
}

TEST(CaseErrors, UnknownKeyInBody) {
  std::string text = minimal_case() + replace(kCircle, "[0.0, 0.0]", "[0.0, 1e-2]");
  text += "colour = \"red\"\n";
  expect_error(text, "body[1].colour", {"unknown key"});
}

TEST(CaseErrors, WrongType) {
  expect_error(replace(minimal_case(), "density = 1000.0", "density = \"water\""), "fluid.density",
               {"expected a number", "got a string"});
  expect_error(minimal_case() + "[output]\ndiagnostics_every = 2.5\n", "output.diagnostics_every",
               {"expected an integer", "got a float (2.5)"});
  expect_error(replace(minimal_case(), "[fluid]", "fluid = 3\n[other]"), "fluid",
               {"expected a table", "got an integer"});
  expect_error(replace(minimal_case(), "[[body]]", "[body]"), "body",
               {"expected an array of tables", "[[body]]"});
  expect_error(minimal_case() + "[output]\nformats = [\"vtu\", 3]\n", "output.formats",
               {"element 1", "expected a string"});
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = [2e-3]"), "body[0].radius",
               {"expected a number", "got an array"});
}

TEST(CaseErrors, MissingRequiredKey) {
  expect_error(replace(minimal_case(), "sound_speed = 20.0", ""), "fluid.sound_speed",
               {"required key missing"});
  expect_error(replace(minimal_case(), "radius = 2e-3", ""), "body[0].radius",
               {"required key missing", "circle"});
  expect_error(replace(minimal_case(), "[time]\nend = 0.01", ""), "time.end",
               {"required key missing"});
  expect_error(std::string(kHead), "body", {"at least one [[body]]"});
}

TEST(CaseErrors, OutOfRange) {
  expect_error(replace(minimal_case(), "density = 1000.0", "density = -1"), "fluid.density",
               {"must be > 0 (got -1)"});
  expect_error(replace(minimal_case(), "spacing = 2.5e-4", "spacing = 0"), "discretization.spacing",
               {"must be > 0 (got 0)"});
  expect_error(replace(minimal_case(), "sound_speed = 20.0", "sound_speed = -20"),
               "fluid.sound_speed", {"must be > 0 (got -20)"});
  expect_error(replace(minimal_case(), "sound_speed = 20.0", "sound_speed = nan"),
               "fluid.sound_speed", {"must be finite"});
  expect_error(minimal_case() + "[output]\nformats = [\"gif\"]\n", "output.formats",
               {"one of vtu, png, csv", "\"gif\""});
  expect_error(minimal_case() + "[output]\nformats = [\"png\", \"png\"]\n", "output.formats",
               {"listed twice"});
  expect_error(replace(minimal_case(), "[time]", "[time]\ncfl = 0"), "time.cfl",
               {"must be in (0, 1] (got 0)"});
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = -2e-3"), "body[0].radius",
               {"must be > 0"});
}

TEST(CaseErrors, DensityDiffusionNeedsTheContinuityDensity) {
  expect_error(replace(minimal_case(), "[discretization]",
                       "[discretization]\ndensity = \"summation\"\ndensity_diffusion = 0.1"),
               "discretization.density_diffusion", {"needs discretization.density", "summation"});
  // Not given, the method's diffusion goes with the summation density a case chooses.
  const Case summation = read_case_text(
      replace(minimal_case(), "[discretization]", "[discretization]\ndensity = \"summation\""),
      "s.toml");
  EXPECT_EQ(summation.discretization.density_diffusion, 0.0);
  expect_error(replace(minimal_case(), "[discretization]",
                       "[discretization]\ndensity = \"continuity\"\ndensity_diffusion = 2"),
               "discretization.density_diffusion", {"must be in [0, 1] (got 2)"});
}

TEST(CaseErrors, CorrectedDensityDiffusionNeedsTheDiffusion) {
  expect_error(replace(minimal_case(), "[discretization]",
                       "[discretization]\ndensity_diffusion = 0.0\n"
                       "density_diffusion_form = \"corrected\""),
               "discretization.density_diffusion_form",
               {"needs discretization.density_diffusion > 0"});
  expect_error(replace(minimal_case(), "[discretization]",
                       "[discretization]\ndensity_diffusion_form = \"antuono\""),
               "discretization.density_diffusion_form", {"laplacian", "corrected"});
}

TEST(CaseErrors, DimensionNotTwoOrThree) {
  expect_error(replace(minimal_case(), "dimension = 2", "dimension = 4"), "dimension",
               {"must be 2 or 3 (got 4)"});
}

TEST(CaseErrors, VectorOfWrongLength) {
  std::string text = minimal_case() + replace(kCircle, "[0.0, 0.0]", "[0.0, 1e-2, 0.0]");
  expect_error(text, "body[1].center", {"expected 2 numbers, got 3"});
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = 2e-3\nvelocity = 1.0"),
               "body[0].velocity", {"expected an array of 2 numbers"});
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = 2e-3\nangular_velocity = [1]"),
               "body[0].angular_velocity", {"expected a number in 2D"});
}

TEST(CaseErrors, ShapeForTheWrongDimension) {
  expect_error(replace(minimal_case(), "\"circle\"", "\"sphere\""), "body[0].shape",
               {"sphere is a 3D shape", "dimension 2"});
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = 2e-3\nsize = [1e-3, 1e-3]"),
               "body[0].size", {"not allowed for shape circle", "radius"});
}

TEST(CaseErrors, OverlappingBodies) {
  const std::string text = minimal_case() + replace(kCircle, "[0.0, 0.0]", "[3e-3, 0.0]");
  expect_error(text, "body[1]", {"overlaps body[0]"});
}

TEST(CaseErrors, ShapeYieldsNoParticles) {
  expect_error(replace(minimal_case(), "radius = 2e-3", "radius = 1e-5"), "body[0]",
               {"shape yields no particles", "radius 1e-05 m", "0.000125"});
  expect_error(replace(minimal_case(), "spacing = 2.5e-4", "spacing = 1e-2"), "body[0]",
               {"shape yields no particles"});
}

TEST(CaseErrors, TooManyParticles) {
  expect_error(replace(minimal_case(), "spacing = 2.5e-4", "spacing = 1e-7"),
               "discretization.spacing", {"particles at spacing 1e-07 m", "GiB", "use a larger spacing"});
}

TEST(CaseErrors, DomainBoxInsideOut) {
  expect_error(minimal_case() + "\n[domain]\nbox_min = [0.0, -1.0]\nbox_max = [-1.0, 1.0]\n",
               "domain.box_max", {"must be above domain.box_min", "axis 0"});
  // One corner alone: the other is the origin, here below it.
  expect_error(minimal_case() + "\n[domain]\nbox_min = [1.0, 1.0]\n", "domain.box_max",
               {"both corners zero means no box"});
}

TEST(CaseErrors, MissingFile) {
  try {
    read_case_file(kCasesDir / "no_such_case.toml");
    ADD_FAILURE() << "expected a CaseError";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

TEST(CaseErrors, MessageFormat) {
  const CaseError e("cases/x.toml", "fluid.density", "must be > 0 (got -1)");
  EXPECT_STREQ(e.what(), "cases/x.toml: fluid.density: must be > 0 (got -1)");
}

}  // namespace
}  // namespace meniscus
