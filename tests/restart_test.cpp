// Runs that survive, through the program as a user drives it: a run stopped (by max_steps, by a
// signal) and resumed gives files bitwise equal to the uninterrupted run's, 2D and 3D with
// surface tension; a second signal exits at once leaving only whole files; numerical faults
// stop with the particle named, the last good state and a checkpoint; bad resumes are refused.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../app/exit_codes.hpp"
#include "cli_test_support.hpp"
#include "output_check_support.hpp"
#include "meniscus/io/checkpoint_series.hpp"
#include "meniscus/io/pvd_writer.hpp"

extern char** environ;

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using cli_test::run_meniscus;
using cli_test::shell_quote;
using output_check::expect_complete_outputs;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t line_count(const fs::path& p) {
  const std::string text = read_file(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Every file of `a`'s frames, snapshots, diagnostics and series is in `b` with the same bytes.
void expect_same_results(const fs::path& a, const fs::path& b) {
  std::vector<fs::path> files = {"diagnostics.csv"};
  for (const auto& e : fs::directory_iterator(a)) {
    if (e.path().extension() == ".pvd") files.push_back(e.path().filename());
  }
  for (const char* sub : {"frames", "snapshots"}) {
    if (!fs::exists(a / sub)) continue;
    for (const auto& e : fs::directory_iterator(a / sub)) files.push_back(fs::path(sub) / e.path().filename());
  }
  ASSERT_GT(files.size(), 3u);
  for (const fs::path& f : files) {
    ASSERT_TRUE(fs::exists(b / f)) << f;
    EXPECT_TRUE(read_file(a / f) == read_file(b / f)) << f << " differs";
  }
  for (const char* sub : {"frames", "snapshots"}) {
    if (!fs::exists(b / sub)) continue;
    for (const auto& e : fs::directory_iterator(b / sub)) {
      EXPECT_TRUE(fs::exists(a / sub / e.path().filename())) << "extra file " << e.path();
    }
  }
}

// The value of `column` in the last row of a diagnostics.csv.
double last_value(const fs::path& csv, const std::string& column) {
  std::istringstream text(read_file(csv));
  std::string header, line, row;
  std::getline(text, header);
  while (std::getline(text, line)) row = line;
  std::istringstream names(header), values(row);
  for (std::string name, value; std::getline(names, name, ',') && std::getline(values, value, ',');) {
    if (name == column) return std::stod(value);
  }
  ADD_FAILURE() << "no column " << column << " in " << csv;
  return 0.0;
}

// The program started in the background, its output in a file, so that a test can signal it.
class Child {
 public:
  Child(const std::string& arguments, const fs::path& log) {
    const std::string command = "exec " + std::string(MENISCUS_EXE) + " " + arguments + " > " +
                                shell_quote(log.string()) + " 2>&1";
    const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  void signal(int s) const { ::kill(pid_, s); }
  // The exit code, or 128 + the signal that ended it.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // Whether it has ended, without reaping it (wait() still gives its status).
  bool exited() const {
    siginfo_t info{};
    return waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_;
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
};

// Waits until `file` has at least `lines` lines (the run is under way), at most 120 s.
bool wait_for_lines(const fs::path& file, std::size_t lines) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < until) {
    if (fs::exists(file) && line_count(file) >= lines) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class Restart : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("meniscus_restart_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string out(const char* name) const { return shell_quote((dir_ / name).string()); }
  fs::path dir_;
};

// The built-in 2D square drop (sigma = 2.5 N/m, shifting on, reordering every 50 steps),
// 480 steps, frames every 120 steps, checkpoints off the frame schedule.
const std::string k2d =
    "--threads 1 -q --set time.end=6e-4 --set output.every=1.5e-4 --set 'output.formats=[\"vtu\",\"csv\",\"png\"]'";

TEST_F(Restart, ResumedRunIsBitwiseTheUninterruptedOne2d) {
  const auto whole = run_meniscus("run " + k2d +
                                  " --set output.checkpoint_every=2e-4 --set output.checkpoint_keep=10 --out " + out("whole"));
  ASSERT_EQ(whole.exit_code, kExitOk) << whole.output;
  // Checkpoints do not change the run.
  const auto plain = run_meniscus("run " + k2d + " --out " + out("plain"));
  ASSERT_EQ(plain.exit_code, kExitOk) << plain.output;
  expect_same_results(dir_ / "whole", dir_ / "plain");
  // The accumulated works are in the rows compared, and carried by the checkpoint.
  EXPECT_LT(last_value(dir_ / "whole/diagnostics.csv", "viscous_work"), 0.0);
  EXPECT_GT(last_value(dir_ / "whole/diagnostics.csv", "surface_work"), 0.0);

  // Cut at step 233 (off every schedule), resumed.
  const auto cut = run_meniscus("run " + k2d + " --set output.checkpoint_every=2e-4 --set time.max_steps=233 --out " + out("cut"));
  ASSERT_EQ(cut.exit_code, kExitOk) << cut.output;
  ASSERT_TRUE(fs::exists(dir_ / "cut/checkpoints/step_000000000233.checkpoint"));
  const auto resumed = run_meniscus("run --resume " + out("cut") + " --threads 1 -q --set time.max_steps=0");
  ASSERT_EQ(resumed.exit_code, kExitOk) << resumed.output;
  expect_same_results(dir_ / "whole", dir_ / "cut");
  expect_complete_outputs(dir_ / "cut", false);
  const auto summary = nlohmann::json::parse(read_file(dir_ / "cut/summary.json"));
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["resumed_from_step"], 233);
  EXPECT_EQ(summary["steps"], 480);

  // From the periodic checkpoint at step 160 instead (the later ones lost): the rows and frames
  // written after it are dropped and written again, none twice.
  fs::copy(dir_ / "whole", dir_ / "again", fs::copy_options::recursive);
  for (const fs::path& f : checkpoint_files(dir_ / "again/checkpoints")) {
    if (f.filename() != "step_000000000160.checkpoint") fs::remove(f);
  }
  ASSERT_TRUE(fs::exists(dir_ / "again/checkpoints/step_000000000160.checkpoint"));
  const auto again = run_meniscus("run --resume " + out("again") + " --threads 1 -q");
  ASSERT_EQ(again.exit_code, kExitOk) << again.output;
  expect_same_results(dir_ / "whole", dir_ / "again");
}

TEST_F(Restart, ResumedRunIsBitwiseTheUninterruptedOne3dWithSurfaceTension) {
  // The 3D drop of Fig 11 at twice its spacing with the method's defaults (shells, continuity
  // density with delta-SPH, the measured patch, shifting), 40 steps.
  const std::string c3 = shell_quote(std::string(MENISCUS_SOURCE_DIR) + "/cases/oscillating_drop_3d.toml") +
                         " --threads 2 -q --set discretization.spacing=5e-4 --set relax.packing_sweeps=60"
                         " --set output.every=2.5e-5 --set 'output.formats=[\"vtu\"]' --set time.max_steps=40";
  const auto whole = run_meniscus("run " + c3 + " --out " + out("whole"));
  ASSERT_EQ(whole.exit_code, kExitOk) << whole.output;
  const auto cut = run_meniscus("run " + c3 + " --set time.max_steps=17 --out " + out("cut"));
  ASSERT_EQ(cut.exit_code, kExitOk) << cut.output;
  const auto resumed = run_meniscus("run --resume " + out("cut") + " --threads 2 -q --set time.max_steps=40");
  ASSERT_EQ(resumed.exit_code, kExitOk) << resumed.output;
  expect_same_results(dir_ / "whole", dir_ / "cut");
  expect_complete_outputs(dir_ / "cut", false);
}

TEST_F(Restart, SignalStopsAfterTheStepWithACheckpointAndResumeFinishesBitwise) {
  const std::string args = k2d + " --set time.end=1.2e-3";
  const auto whole = run_meniscus("run " + args + " --out " + out("whole"));
  ASSERT_EQ(whole.exit_code, kExitOk) << whole.output;
  for (int s : {SIGTERM, SIGINT}) {
    const fs::path run = dir_ / ("signal" + std::to_string(s));
    Child child("run " + args + " --out " + shell_quote(run.string()), dir_ / "log.txt");
    ASSERT_TRUE(wait_for_lines(run / "diagnostics.csv", 150)) << read_file(dir_ / "log.txt");
    child.signal(s);
    EXPECT_EQ(child.wait(), kExitInterrupted) << read_file(dir_ / "log.txt");
    const std::string log = read_file(dir_ / "log.txt");
    EXPECT_NE(log.find("stopped by signal " + std::to_string(s)), std::string::npos) << log;
    EXPECT_NE(log.find("meniscus run --resume"), std::string::npos) << log;
    expect_complete_outputs(run, true);
    const auto summary = nlohmann::json::parse(read_file(run / "summary.json"));
    EXPECT_EQ(summary["status"], "interrupted");
    ASSERT_EQ(checkpoint_files(run / "checkpoints").size(), 1u);
    const auto resumed = run_meniscus("run --resume " + shell_quote(run.string()) + " --threads 1 -q");
    ASSERT_EQ(resumed.exit_code, kExitOk) << resumed.output;
    expect_same_results(dir_ / "whole", run);
  }
}

TEST_F(Restart, ASecondRunIntoTheSameFolderIsRefusedWhileTheFirstWritesAndAllowedAfterAKill) {
  const fs::path run = dir_ / "run";
  // Long enough to be still running through the refusals below.
  Child first("run " + k2d + " --set time.end=1 --set output.checkpoint_every=1e-5 --out " +
                  shell_quote(run.string()),
              dir_ / "first.txt");
  ASSERT_TRUE(wait_for_lines(run / "diagnostics.csv", 20)) << read_file(dir_ / "first.txt");
  const std::string held = "another meniscus run is writing into this folder (process " +
                           std::to_string(first.pid()) + ")";
  for (const std::string& second :
       {"run " + k2d + " --out " + out("run"), "run --resume " + out("run") + " -q",
        "run --branch " + out("run") + " --out " + out("run") + " -q"}) {
    const auto o = run_meniscus(second);
    EXPECT_NE(o.exit_code, kExitOk) << second;
    if (second.starts_with("run --branch")) continue;  // refused sooner: its own folder
    EXPECT_EQ(o.exit_code, kExitIo) << o.output;
    EXPECT_NE(o.output.find(held), std::string::npos) << o.output;
  }
  ASSERT_FALSE(first.exited()) << read_file(dir_ / "first.txt");
  // A branch of the running run into a folder of its own is fine.
  const auto branch = run_meniscus("run --branch " + out("run") + " --out " + out("branch") +
                                   " --set time.end=1e-4 -q --threads 1");
  EXPECT_EQ(branch.exit_code, kExitOk) << branch.output;
  // The kernel drops the lock of a killed run: the folder can be resumed at once.
  first.signal(SIGKILL);
  EXPECT_EQ(first.wait(), 128 + SIGKILL);
  const auto resumed =
      run_meniscus("run --resume " + out("run") + " --set time.end=1e-4 -q --threads 1");
  EXPECT_EQ(resumed.exit_code, kExitOk) << resumed.output;
}

TEST_F(Restart, SecondSignalExitsAtOnceLeavingOnlyWholeFiles) {
  // Full-size 3D drop: a step takes long enough for the second signal to land inside it.
  const std::string c3 = shell_quote(std::string(MENISCUS_SOURCE_DIR) + "/cases/oscillating_drop_3d.toml") +
                         " --threads 1 --set relax.packing_sweeps=5 --set relax.capillary_times=0 "
                         "--set output.every=1e-6 --set "
                         "output.checkpoint_every=2e-6";
  const fs::path run = dir_ / "run";
  Child child("run " + c3 + " --out " + shell_quote(run.string()), dir_ / "log.txt");
  ASSERT_TRUE(wait_for_lines(run / "diagnostics.csv", 4)) << read_file(dir_ / "log.txt");
  // Two signals sent back to back can merge into one delivery: keep signalling until it is gone.
  child.signal(SIGINT);
  for (int k = 0; k < 1000 && !child.exited(); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    child.signal(SIGINT);
  }
  EXPECT_EQ(child.wait(), 128 + SIGINT) << read_file(dir_ / "log.txt");
  expect_complete_outputs(run, true);
}

TEST_F(Restart, ParticleLeavingTheBoxStopsWithTheLastGoodStateAndACheckpoint) {
  // The square drop moving up at 1 m/s, with the box's top 10 um above it.
  const std::string args = k2d +
                           " --set 'body.0.velocity=[0,1]' --set 'domain.box_min=[-0.01,-0.01]' "
                           "--set 'domain.box_max=[0.01,3.76e-3]' --out " + out("box");
  const auto r = run_meniscus("run " + args);
  ASSERT_EQ(r.exit_code, kExitNumerical) << r.output;
  EXPECT_NE(r.output.find("left the [domain] box"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("box [-0.01, -0.01] to [0.01, 0.00376] m"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "box/last_good_state.vtu"));
  ASSERT_EQ(checkpoint_files(dir_ / "box/checkpoints").size(), 1u);
  expect_complete_outputs(dir_ / "box", true);
  const auto summary = nlohmann::json::parse(read_file(dir_ / "box/summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_NE(summary["error"].get<std::string>().find("box"), std::string::npos);
  // The guard widened, the run goes on from the last good state.
  const auto resumed = run_meniscus("run --resume " + out("box") +
                                    " -q --set 'domain.box_max=[0.01,0.01]' --set time.end=2e-5");
  EXPECT_EQ(resumed.exit_code, kExitOk) << resumed.output;
}

TEST_F(Restart, TimeStepBelowTheFloorStops) {
  // Adaptive step: dt = cfl h / (c + max |v|) falls below 0.999 of its start as the drop moves.
  const auto r = run_meniscus("run " + k2d + " --set time.step_control=adaptive --set time.dt_min=1.24875e-6 --out " + out("floor"));
  ASSERT_EQ(r.exit_code, kExitNumerical) << r.output;
  EXPECT_NE(r.output.find("fell below time.dt_min = 1.24875e-06 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(set by the speed limit)"), std::string::npos) << r.output;
  EXPECT_EQ(checkpoint_files(dir_ / "floor/checkpoints").size(), 1u);
  expect_complete_outputs(dir_ / "floor", true);
  // A fixed step below the floor is refused before the first step.
  const auto fixed = run_meniscus("run " + k2d + " --set time.dt_min=2e-6 --out " + out("fixed"));
  EXPECT_EQ(fixed.exit_code, kExitNumerical) << fixed.output;
  EXPECT_NE(fixed.output.find("at step 0"), std::string::npos) << fixed.output;
}

// Every regular file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> folder_contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_file(e.path());
  }
  return files;
}

// The step numbers of diagnostics.csv's rows, in order.
std::vector<long> row_steps(const fs::path& csv) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);  // header
  std::vector<long> steps;
  while (std::getline(in, line)) steps.push_back(std::stol(line.substr(0, line.find(','))));
  return steps;
}

TEST_F(Restart, BranchChangesTheMethodFromACheckpointAndLeavesTheSourceAlone) {
  const auto source = run_meniscus("run " + k2d + " --set output.checkpoint_every=2e-4 --set output.checkpoint_keep=10 --out " +
                                   out("source"));
  ASSERT_EQ(source.exit_code, kExitOk) << source.output;
  const auto before = folder_contents(dir_ / "source");
  const std::string from = out("source") + "/checkpoints/step_000000000160.checkpoint";
  const auto branch = run_meniscus("run --branch " + from + " --out " + out("branch") +
                                   " --threads 1 -q --set fluid.surface_tension=1.25 --set discretization.xsph_epsilon=0.25"
                                   " --set output.every=5e-5");
  ASSERT_EQ(branch.exit_code, kExitOk) << branch.output;
  EXPECT_TRUE(folder_contents(dir_ / "source") == before) << "the source run was changed";
  expect_complete_outputs(dir_ / "branch", false);

  const auto summary = nlohmann::json::parse(read_file(dir_ / "branch/summary.json"));
  EXPECT_EQ(summary["status"], "complete");
  EXPECT_EQ(summary["steps"], 480);
  EXPECT_EQ(summary["branched_from"]["step"], 160);
  EXPECT_EQ(summary["branched_from"]["changed"],
            nlohmann::json::array({"fluid.surface_tension=1.25", "discretization.xsph_epsilon=0.25", "output.every=5e-5"}));
  // The shorter frame interval from the branch point on: the source's frames 0-1 at 0 and
  // 1.5e-4 s, then one every 5e-5 s from the checkpoint at 2e-4 s (step 160) to 6e-4 s.
  const PvdSeries series = PvdSeries::read(dir_ / "branch/square_drop_2d.pvd");
  ASSERT_EQ(series.entries().size(), 2u + 8u);
  EXPECT_NEAR(series.entries()[2].time, 2.5e-4, 1e-12);
  EXPECT_NEAR(series.entries().back().time, 6e-4, 1e-12);
  EXPECT_NE(read_file(dir_ / "branch/case.toml").find("surface_tension = 1.25"), std::string::npos);

  // The source's rows up to the checkpoint, then the branch's own: none lost, none twice.
  std::istringstream src(read_file(dir_ / "source/diagnostics.csv")), br(read_file(dir_ / "branch/diagnostics.csv"));
  std::string a, b;
  std::getline(src, a);
  std::getline(br, b);
  EXPECT_EQ(a, b);  // header
  const auto steps = row_steps(dir_ / "branch/diagnostics.csv");
  EXPECT_EQ(steps, row_steps(dir_ / "source/diagnostics.csv"));
  long differing = 0;
  for (long s : steps) {
    std::getline(src, a);
    std::getline(br, b);
    if (s <= 160) {
      EXPECT_EQ(a, b) << "row of step " << s;
    }
    differing += a != b;
  }
  EXPECT_EQ(differing, 480 - 160) << "every row after the branch point reflects the new settings";

  // The branch's start checkpoint continues it bitwise.
  fs::copy(dir_ / "branch", dir_ / "again", fs::copy_options::recursive);
  for (const fs::path& f : checkpoint_files(dir_ / "again/checkpoints")) {
    if (f.filename() != "step_000000000160.checkpoint") fs::remove(f);
  }
  const auto again = run_meniscus("run --resume " + out("again") + " --threads 1 -q");
  ASSERT_EQ(again.exit_code, kExitOk) << again.output;
  expect_same_results(dir_ / "branch", dir_ / "again");

  // What made the particles cannot change, and the source folder is not an output folder.
  const auto spacing = run_meniscus("run --branch " + out("source") + " --out " + out("bad") +
                                    " -q --set discretization.spacing=1e-4");
  EXPECT_EQ(spacing.exit_code, kExitBadCase) << spacing.output;
  EXPECT_NE(spacing.output.find("discretization.spacing: cannot change on --branch"), std::string::npos) << spacing.output;
  const auto into_source = run_meniscus("run --branch " + out("source") + " --out " + out("source") + " -q");
  EXPECT_EQ(into_source.exit_code, kExitBadCase) << into_source.output;
  EXPECT_NE(into_source.output.find("output folder of its own"), std::string::npos) << into_source.output;
  EXPECT_TRUE(folder_contents(dir_ / "source") == before) << "a refused branch changed the source run";
}

TEST_F(Restart, BadResumesAreRefused) {
  const auto none = run_meniscus("run --resume " + out("nothing") + " -q");
  EXPECT_EQ(none.exit_code, kExitBadCheckpoint) << none.output;
  EXPECT_NE(none.output.find("no checkpoint files"), std::string::npos) << none.output;

  const auto cut = run_meniscus("run " + k2d + " --set output.checkpoint_every=2e-4 --set time.max_steps=400 --out " + out("cut"));
  ASSERT_EQ(cut.exit_code, kExitOk) << cut.output;
  const auto physics = run_meniscus("run --resume " + out("cut") + " -q --set fluid.surface_tension=1");
  EXPECT_EQ(physics.exit_code, kExitBadCase) << physics.output;
  EXPECT_NE(physics.output.find("fluid.surface_tension: cannot change on --resume"), std::string::npos) << physics.output;

  // The newest damaged: refused by name, the one before used.
  const auto files = checkpoint_files(dir_ / "cut/checkpoints");
  ASSERT_GE(files.size(), 2u);
  {
    std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(1000);
    f.put('\x55');
  }
  const auto resumed = run_meniscus("run --resume " + out("cut") + " -q --set time.max_steps=0");
  EXPECT_EQ(resumed.exit_code, kExitOk) << resumed.output;
  EXPECT_NE(resumed.output.find("checkpoint refused, using an older one"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("checksum mismatch"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find(files[1].filename().string()), std::string::npos) << resumed.output;
}

}  // namespace
}  // namespace meniscus
