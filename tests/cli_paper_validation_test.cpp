// `meniscus validate-paper` as a user runs it, on a temporary cases folder holding a tiny copy
// of the oscillating drop (spacing 1 mm, about 50 particles): six runs in a few seconds, the
// report and its JSON listing them, reuse on the second call, an interrupted run resumed, a
// failed run reported without stopping the others, and bad input refused before anything runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../app/exit_codes.hpp"
#include "cli_test_support.hpp"
#include "io_test_support.hpp"
#include "meniscus/io/checkpoint_series.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using cli_test::Outcome;
using cli_test::run_meniscus;
using cli_test::shell_quote;
using io_test::read_all;
using io_test::TempDir;

// The oscillating drop of cases/oscillating_drop_2d.toml (R = 4 mm, aspect ratio 1.1) at
// dx = 1 mm: about 50 particles, a few thousand steps per run.
constexpr const char* kTinyDrop = R"(name = "tiny_drop"
dimension = 2
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
surface_tension = 2.5
[discretization]
spacing = 1.0e-3
density = "continuity"
shifting = 0.01
[time]
end = 0.03
[[body]]
shape = "ellipse"
center = [0.0, 0.0]
semi_axes = [4.195235392680606e-3, 3.813850356982369e-3]
[output]
every = 1.0e-4
formats = ["vtu", "png"]
)";

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

struct Folders {
  TempDir dir;
  fs::path cases = dir / "cases", out = dir / "report", runs = dir / "runs";
  explicit Folders(const std::string& drop = kTinyDrop) {
    fs::create_directories(cases);
    std::ofstream(cases / "oscillating_drop_2d.toml") << drop;
  }
  std::string arguments() const {
    return "validate-paper --only frequency_2d_798 --quick --jobs 2 --cases " +
           shell_quote(cases.string()) + " --out " + shell_quote(out.string()) + " --keep-runs " +
           shell_quote(runs.string());
  }
};

TEST(CliValidatePaper, SixRunsOfATinyDropThenReused) {
  const Folders f;
  Outcome o = run_meniscus(f.arguments());
  ASSERT_EQ(o.exit_code, kExitOk) << o.output;
  EXPECT_NE(o.output.find("total: 6 runs"), std::string::npos) << o.output;  // the plan
  EXPECT_NE(o.output.find("validate-paper: 6 runs (0 reused, 0 failed)"), std::string::npos)
      << o.output;
  ASSERT_TRUE(fs::exists(f.out / "dynamics.md"));
  ASSERT_TRUE(fs::exists(f.out / "dynamics.json"));
  EXPECT_TRUE(fs::exists(f.out / "dynamics" / "frequency_2d.png"));
  EXPECT_TRUE(fs::exists(f.out / "dynamics" / "frequency_error.png"));
  const std::string md = read_all(f.out / "dynamics.md");
  // Each run has a row in the runs table and one in the energy budget.
  EXPECT_EQ(count_of(md, "| frequency_2d_798/sigma_"), 12u) << md;
  EXPECT_NE(md.find("## Energy budget"), std::string::npos);
  EXPECT_NE(md.find("--only"), std::string::npos);
  EXPECT_NE(md.find("Quick mode"), std::string::npos);
  const auto j = nlohmann::json::parse(read_all(f.out / "dynamics.json"));
  ASSERT_EQ(j["runs"].size(), 6u);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["status"], "complete") << run.dump(1);
    EXPECT_TRUE(run["wall_seconds"].is_number());
    EXPECT_TRUE(fs::exists(f.runs / run["name"].get<std::string>() / "log.txt"));
  }
  EXPECT_EQ(j["frequency"].size(), 1u);
  EXPECT_EQ(j["frequency"][0]["rows"].size(), 6u);
  EXPECT_EQ(j["groups"], nlohmann::json::array({"frequency_2d_798"}));
  // The case as run: sigma and the end time from the rule, no frames.
  const std::string run_case = read_all(f.runs / "frequency_2d_798" / "sigma_0.5" / "case.toml");
  EXPECT_NE(run_case.find("surface_tension = 0.5"), std::string::npos) << run_case;
  EXPECT_NE(run_case.find("formats = []"), std::string::npos) << run_case;

  // Again: every run is reused, nothing runs.
  o = run_meniscus(f.arguments());
  ASSERT_EQ(o.exit_code, kExitOk) << o.output;
  EXPECT_EQ(count_of(o.output, "reused "), 6u) << o.output;
  EXPECT_EQ(o.output.find("started "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("6 runs (6 reused, 0 failed)"), std::string::npos) << o.output;
  for (const auto& entry : fs::recursive_directory_iterator(f.dir.path()))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST(CliValidatePaper, AFailedRunIsReportedAndTheOthersFinish) {
  const Folders f;
  // A folder where that run must write its case.toml: it fails with an I/O error.
  fs::create_directories(f.runs / "frequency_2d_798" / "sigma_2" / "case.toml" / "blocker");
  const Outcome o = run_meniscus(f.arguments());
  EXPECT_EQ(o.exit_code, kExitFailure) << o.output;
  EXPECT_NE(o.output.find("sigma_2: failed (exit 4)"), std::string::npos) << o.output;
  const auto j = nlohmann::json::parse(read_all(f.out / "dynamics.json"));
  ASSERT_EQ(j["runs"].size(), 6u);
  int failed = 0;
  for (const auto& run : j["runs"]) {
    if (run["status"] == "failed") {
      ++failed;
      EXPECT_EQ(run["exit_code"], kExitIo);
      EXPECT_NE(run["error"].get<std::string>().find("case.toml"), std::string::npos)
          << run.dump(1);
    }
  }
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(j["frequency"][0]["status"], "NOT MET");
  const std::string md = read_all(f.out / "dynamics.md");
  EXPECT_NE(md.find("failed (exit 4)"), std::string::npos) << md;
}

TEST(CliValidatePaper, AnInterruptedRunIsResumedBitwiseAndAFailedOneRunAgain) {
  // Checkpoints every 2 ms of the tiny drop's 20-64 ms; each run also writes one at its end.
  const Folders f(std::string(kTinyDrop) + "checkpoint_every = 2.0e-3\n");
  Outcome o = run_meniscus(f.arguments());
  ASSERT_EQ(o.exit_code, kExitOk) << o.output;
  const fs::path killed = f.runs / "frequency_2d_798" / "sigma_2";
  const fs::path failed = f.runs / "frequency_2d_798" / "sigma_3";
  const std::string whole = read_all(killed / "diagnostics.csv");
  // As if killed after its last diagnostics row but before its final checkpoint and summary.
  std::vector<fs::path> checkpoints = checkpoint_files(killed / "checkpoints");
  ASSERT_GE(checkpoints.size(), 2u);
  fs::remove(checkpoints.front());
  fs::remove(killed / "summary.json");
  const std::string stem = checkpoints[1].stem().string();  // step_NNNNNNNNNNNN
  const long resume_step = std::stol(stem.substr(stem.find('_') + 1));
  // A run that failed is started again, not resumed: its checkpoint would fail the same way.
  auto summary = nlohmann::json::parse(read_all(failed / "summary.json"));
  summary["status"] = "failed";
  std::ofstream(failed / "summary.json") << summary.dump();

  o = run_meniscus(f.arguments());
  ASSERT_EQ(o.exit_code, kExitOk) << o.output;
  EXPECT_NE(o.output.find("interrupted " + killed.string() + ": to resume from " +
                          checkpoints[1].string()),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("resumed frequency_2d_798/sigma_2\n"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("started frequency_2d_798/sigma_3\n"), std::string::npos) << o.output;
  EXPECT_EQ(count_of(o.output, "started "), 1u) << o.output;
  EXPECT_NE(o.output.find("6 runs (4 reused, 0 failed)"), std::string::npos) << o.output;
  // Resumed bitwise: the rows after the checkpoint written again, the same.
  EXPECT_EQ(read_all(killed / "diagnostics.csv"), whole);
  EXPECT_NE(read_all(killed / "log.txt").find("resuming from"), std::string::npos);
  const auto j = nlohmann::json::parse(read_all(f.out / "dynamics.json"));
  int resumed = 0;
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["status"], "complete") << run.dump(1);
    if (run.contains("resumed_from_step")) {
      ++resumed;
      EXPECT_EQ(run["name"], "frequency_2d_798/sigma_2");
      EXPECT_EQ(run["resumed_from_step"], resume_step);
    }
  }
  EXPECT_EQ(resumed, 1);
  EXPECT_NE(read_all(f.out / "dynamics.md")
                .find(fmt::format("resumed at step {} (wall time from there)", resume_step)),
            std::string::npos);

  // --rerun starts even an interrupted run again.
  fs::remove(killed / "summary.json");
  o = run_meniscus(f.arguments() + " --rerun");
  ASSERT_EQ(o.exit_code, kExitOk) << o.output;
  EXPECT_EQ(o.output.find("resumed "), std::string::npos) << o.output;
  EXPECT_EQ(count_of(o.output, "started "), 6u) << o.output;
  EXPECT_EQ(read_all(killed / "diagnostics.csv"), whole);
}

TEST(CliValidatePaper, BadInputIsRefusedBeforeAnythingRuns) {
  const Folders f;
  Outcome o =
      run_meniscus("validate-paper --only frequency_4d --out " + shell_quote(f.out.string()));
  EXPECT_EQ(o.exit_code, kExitUsage) << o.output;
  EXPECT_NE(o.output.find("frequency_4d"), std::string::npos) << o.output;
  // The cube's case file is not in the folder.
  o = run_meniscus("validate-paper --only cube_3d --cases " + shell_quote(f.cases.string()) +
                   " --out " + shell_quote(f.out.string()) + " --keep-runs " +
                   shell_quote(f.runs.string()));
  EXPECT_EQ(o.exit_code, kExitIo) << o.output;
  EXPECT_NE(o.output.find((f.cases / "cube_drop_3d.toml").string()), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("--cases"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(f.out));
  EXPECT_FALSE(fs::exists(f.runs));
}

}  // namespace
}  // namespace meniscus
