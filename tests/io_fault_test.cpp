// I/O faults in a real run: the meniscus program as a child process on a small case, with a
// file-size limit (a full disk anywhere, no mount needed), a full tmpfs, a read-only folder and
// its output folder removed mid-run. Each must exit 4 naming the path and the system's reason,
// and leave only complete files under final names: VTUs whose blocks all end where they should,
// CSVs of whole rows, PNGs whose chunks check out, a .pvd naming frames that exist, checkpoints
// that verify, no summary claiming success, no temporaries.
#include <fcntl.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../app/exit_codes.hpp"
#include "io_test_support.hpp"
#include "output_check_support.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/checkpoint_series.hpp"
#include "meniscus/io/pvd_writer.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using io_test::read_all;
using io_test::TempDir;
using output_check::expect_complete_outputs;
using output_check::expect_complete_vtu;
using output_check::expect_whole_rows;

// 208 particles; a frame is a 38 kB VTU, a 31 kB CSV and a 120 kB PNG, a diagnostics row 400 B,
// case.toml 7.4 kB. 70 steps, 11 frames.
constexpr const char* kFaultCase = R"(name = "fault"
dimension = 2
[fluid]
density = 1000.0
viscosity = 1.0e-3
sound_speed = 20.0
[discretization]
spacing = 2.5e-4
[time]
end = 2.0e-4
[[body]]
shape = "circle"
center = [0.0, 0.0]
radius = 2.0e-3
fill = "lattice"
[output]
every = 2.0e-5
formats = ["vtu", "csv", "png"]
)";

struct ChildResult {
  int exit_code = -1;  // -1: killed by a signal (`signal`) or not started
  int signal = 0;
  bool timed_out = false;
  std::string out, err;
  double seconds = 0.0;
};

struct ChildOptions {
  rlim_t file_size_limit = RLIM_INFINITY;
  double timeout_seconds = 30.0;
  std::function<void()> every_tick;  // called every ~10 ms while the child runs
};

// Runs the meniscus program with `args`, stdout and stderr captured apart.
ChildResult run_child(const std::vector<std::string>& args, const ChildOptions& options = {}) {
  ChildResult result;
  std::vector<std::string> all = {MENISCUS_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return result;
  }
  const auto start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Async-signal-safe calls only until exec.
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    if (options.file_size_limit != RLIM_INFINITY) {
      // Ignored, SIGXFSZ no longer kills: write() returns EFBIG, as a full disk returns ENOSPC.
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{options.file_size_limit, options.file_size_limit};
      if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (pid < 0) {
    ADD_FAILURE() << "fork: " << std::strerror(errno);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    return result;
  }
  std::array<pollfd, 2> fds = {pollfd{out_pipe[0], POLLIN, 0}, pollfd{err_pipe[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks = {&result.out, &result.err};
  int open_fds = 2;
  while (open_fds > 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > options.timeout_seconds) {
      result.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (::poll(fds.data(), fds.size(), 10) < 0 && errno != EINTR) break;
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].fd < 0 || fds[k].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof(buffer));
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
    if (options.every_tick) options.every_tick();
  }
  for (const auto& f : fds) {
    if (f.fd >= 0) ::close(f.fd);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string describe(const ChildResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.signal ? " signal " + std::to_string(r.signal) : "") +
         (r.timed_out ? " (timed out)" : "") + "\nstderr:\n" + r.err;
}

std::string regex_escaped(const std::string& text) {
  static const std::regex kSpecial(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(text, kSpecial, R"(\$&)");
}

// The run failed with exit 4 and "cannot <verb> PATH: REASON" on stderr, PATH in `folder`.
void expect_io_failure(const ChildResult& r, const fs::path& folder, const std::string& reason) {
  EXPECT_EQ(r.exit_code, kExitIo) << describe(r);
  EXPECT_FALSE(r.timed_out);
  const std::regex line("meniscus: I/O error: cannot (write|create|read) (" + regex_escaped(folder.string()) +
                        "[^\n]*): " + reason + "\n");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(r.err, m, line))
      << "stderr should name a path in " << folder << " and \"" << reason << "\":\n" << r.err;
}

fs::path write_case(const TempDir& dir, const std::string& text = kFaultCase) {
  const fs::path file = dir / "fault.toml";
  std::ofstream(file) << text;
  return file;
}

std::vector<std::string> run_args(const fs::path& file, const fs::path& out,
                                  std::vector<std::string> sets = {}) {
  std::vector<std::string> args = {"run", file.string(), "--out", out.string(), "--threads", "1"};
  for (auto& s : sets) {
    args.push_back("--set");
    args.push_back(std::move(s));
  }
  return args;
}

// A tmpfs on a folder of its own, unmounted (lazily) at the end. Needs CAP_SYS_ADMIN.
class TmpfsMount {
 public:
  TmpfsMount(const fs::path& dir, const std::string& options, unsigned long flags = 0) : dir_(dir) {
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV | flags, options.c_str()) == 0) {
      mounted_ = true;
    } else {
      error_ = std::strerror(errno);
    }
  }
  ~TmpfsMount() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }
  bool remount_read_only(const std::string& options) {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV,
                   options.c_str()) == 0;
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string error_;
};

// ---------------------------------------------------------------------------------------------
// AppendFile on its own

TEST(IoFaultAppendFile, FullDeviceFailsTheAppend) {
  // Unbuffered: the row that does not fit is refused by append() itself.
  AppendFile f("/dev/full");
  try {
    f.append("0,0\n");
    FAIL() << "append to /dev/full succeeded";
  } catch (const IoError& e) {
    EXPECT_STREQ(e.what(), "cannot write /dev/full: No space left on device");
  }
  EXPECT_NO_THROW(f.flush());
  EXPECT_NO_THROW(f.close());
}

TEST(IoFaultAppendFile, RowsAreInTheFileAsSoonAsAppended) {
  TempDir dir;
  AppendFile f(dir / "d.csv");
  f.append("a,b\n");
  f.append("1,2\n");
  EXPECT_EQ(read_all(dir / "d.csv"), "a,b\n1,2\n");  // no flush, no close
}

TEST(IoFaultAppendFile, RemovedFileIsReported) {
  // Rows appended to an unlinked file would be lost without a word.
  TempDir dir;
  AppendFile f(dir / "d.csv");
  f.append("a,b\n");
  fs::remove(dir / "d.csv");
  try {
    f.append("1,2\n");
    FAIL() << "append to a removed file succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + (dir / "d.csv").string() + ": No such file or directory");
  }
  EXPECT_THROW(f.flush(), IoError);
}

// ---------------------------------------------------------------------------------------------
// Full disk, portable: RLIMIT_FSIZE

TEST(IoFault, FileSizeLimitStopsTheFirstPicture) {
  // 100 kB: case.toml, the diagnostics rows, the first VTU and CSV fit, its 120 kB PNG does not.
  TempDir dir;
  const fs::path out = dir / "out";
  ChildOptions options;
  options.file_size_limit = 100 * 1024;
  const ChildResult r = run_child(run_args(write_case(dir), out), options);
  expect_io_failure(r, out / "snapshots" / "000000.png", "File too large");
  EXPECT_TRUE(fs::exists(out / "frames" / "000000.vtu"));
  EXPECT_TRUE(fs::exists(out / "frames" / "000000.csv"));
  EXPECT_TRUE(fs::exists(out / "fault.pvd"));
  EXPECT_FALSE(fs::exists(out / "snapshots" / "000000.png"));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << read_all(out / "summary.json");
  expect_complete_outputs(out, true);
}

TEST(IoFault, FileSizeLimitCutsDiagnosticsAtAWholeRow) {
  // No frames: diagnostics.csv grows a 400 B row a step until it reaches the limit, almost
  // surely part way through a row, which must then be taken back off.
  TempDir dir;
  const fs::path out = dir / "out";
  ChildOptions options;
  options.file_size_limit = 16 * 1024;
  const ChildResult r = run_child(
      run_args(write_case(dir), out, {"output.formats=[]", "time.end=1e-2"}), options);
  expect_io_failure(r, out / "diagnostics.csv", "File too large");
  ASSERT_TRUE(fs::exists(out / "diagnostics.csv"));
  EXPECT_LE(fs::file_size(out / "diagnostics.csv"), options.file_size_limit);
  EXPECT_GT(fs::file_size(out / "diagnostics.csv"), options.file_size_limit - 1024);
  expect_complete_outputs(out, true);
}

TEST(IoFault, FileSizeLimitOnTmpfsTakesBackThePartialRow) {
  // tmpfs, unlike ext4, writes the part of a row below the limit (a short write) before EFBIG:
  // AppendFile must cut it off again, leaving the file below the limit.
  TempDir dir;
  TmpfsMount disk(dir / "disk", "size=1m,mode=0755");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.error();
  const fs::path out = dir / "disk" / "out";
  ChildOptions options;
  options.file_size_limit = 17 * 1024;
  const ChildResult r = run_child(
      run_args(write_case(dir), out, {"output.formats=[]", "time.end=1e-2"}), options);
  expect_io_failure(r, out / "diagnostics.csv", "File too large");
  ASSERT_TRUE(fs::exists(out / "diagnostics.csv"));
  EXPECT_LT(fs::file_size(out / "diagnostics.csv"), options.file_size_limit);
  expect_complete_outputs(out, true);
}

// ---------------------------------------------------------------------------------------------
// Full disk, real: a small tmpfs

TEST(IoFault, FullTmpfs) {
  // 512 kB hold case.toml and three frames (70 kB each) with a checkpoint (60 kB) after each,
  // not the fourth.
  TempDir dir;
  TmpfsMount disk(dir / "disk", "size=512k,mode=0755");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << disk.error();
  const fs::path out = dir / "disk" / "out";
  const ChildResult r = run_child(run_args(write_case(dir), out,
                                           {"output.formats=[\"vtu\", \"csv\"]",
                                            "output.checkpoint_every=2e-5"}));
  expect_io_failure(r, out, "No space left on device");
  EXPECT_TRUE(fs::exists(out / "frames" / "000001.vtu"));
  EXPECT_FALSE(fs::is_empty(out / "checkpoints"));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << read_all(out / "summary.json");
  expect_complete_outputs(out, true);
}

// ---------------------------------------------------------------------------------------------
// Missing permission

TEST(IoFault, ReadOnlyFolder) {
  // The output folder and its subfolders exist, but nothing can be written in them: a tmpfs
  // remounted read-only (root ignores file modes), else, for other users, mode 0500.
  TempDir dir;
  const fs::path out = dir / "ro";
  TmpfsMount disk(out, "size=1m,mode=0755");
  std::string reason;
  if (disk.mounted()) {
    fs::create_directories(out / "frames");
    fs::create_directories(out / "snapshots");
    ASSERT_TRUE(disk.remount_read_only("size=1m,mode=0755")) << std::strerror(errno);
    reason = "Read-only file system";
  } else if (::geteuid() != 0) {
    fs::create_directories(out / "frames");
    fs::create_directories(out / "snapshots");
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    reason = "Permission denied";
  } else {
    GTEST_SKIP() << "root ignores file modes and cannot mount a read-only tmpfs here: "
                 << disk.error();
  }
  const ChildResult r = run_child(run_args(write_case(dir), out));
  if (!disk.mounted()) fs::permissions(out, fs::perms::owner_all);  // so TempDir can remove it
  // The first file the run makes there: the folder lock (run_folder_lock.hpp).
  expect_io_failure(r, out, reason);
  EXPECT_TRUE(fs::is_empty(out / "frames"));
  expect_complete_outputs(out, true);
}

// ---------------------------------------------------------------------------------------------
// Output folder removed mid-run

// remove_all, again while the run creates or removes files in it as we go.
bool remove_folder(const fs::path& folder) {
  std::error_code ec;
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::remove_all(folder, ec);
    if (!fs::exists(folder, ec)) return true;
  }
  return false;
}

TEST(IoFault, OutputFolderVanishes) {
  TempDir dir;
  const fs::path out = dir / "out";
  bool removed = false;
  ChildOptions options;
  options.every_tick = [&] {
    if (!removed && fs::exists(out / "frames" / "000000.vtu")) removed = remove_folder(out);
  };
  // Long enough (2500 steps, 250 frames) that it cannot finish before the folder is gone.
  const ChildResult r = run_child(
      run_args(write_case(dir), out, {"time.end=8e-3", "output.every=3e-5", "output.formats=[\"vtu\"]"}),
      options);
  ASSERT_TRUE(removed) << describe(r);
  expect_io_failure(r, out, "No such file or directory");
  EXPECT_EQ(r.signal, 0);
  EXPECT_FALSE(fs::exists(out)) << "the run made the folder again";
  expect_complete_outputs(out, true);
}

TEST(IoFault, OutputFolderVanishesBetweenCheckpoints) {
  // No frames, rare diagnostics rows: after the folder is gone the next write is a checkpoint,
  // which must fail too rather than make the folder again (and let the run go on to a summary).
  TempDir dir;
  const fs::path out = dir / "out";
  bool removed = false;
  ChildOptions options;
  options.every_tick = [&] {
    if (!removed && fs::exists(out / "diagnostics.csv")) removed = remove_folder(out);
  };
  // 640 steps, a checkpoint every 32.
  const ChildResult r = run_child(
      run_args(write_case(dir), out,
               {"time.end=2e-3", "output.formats=[]", "output.diagnostics_every=100000",
                "output.checkpoint_every=1e-4"}),
      options);
  ASSERT_TRUE(removed) << describe(r);
  expect_io_failure(r, out, "No such file or directory");
  EXPECT_FALSE(fs::exists(out)) << "the run made the folder again";
  expect_complete_outputs(out, true);
}

// Failures `check` reports (fatal or not), kept from the test's own result.
std::size_t failures_of(const std::function<void()>& check) {
  ::testing::TestPartResultArray results;
  {
    const ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    check();
  }
  return static_cast<std::size_t>(results.size());
}

// The same small case runs to the end and its outputs pass the checks above, which do catch
// the same files cut short.
TEST(IoFault, ChecksPassOnAHealthyRunAndCatchCutFiles) {
  TempDir dir;
  const fs::path out = dir / "out";
  const ChildResult r =
      run_child(run_args(write_case(dir), out, {"output.checkpoint_every=1e-4"}));
  ASSERT_EQ(r.exit_code, kExitOk) << describe(r);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "snapshots" / "000010.png"));
  EXPECT_FALSE(fs::is_empty(out / "checkpoints"));
  expect_complete_outputs(out, false);

  const fs::path cut = dir / "cut";
  fs::create_directories(cut);
  for (const fs::path& file : {out / "frames" / "000003.vtu", out / "frames" / "000003.csv",
                               out / "snapshots" / "000003.png", out / "diagnostics.csv"}) {
    SCOPED_TRACE(file.string());
    const std::string whole = read_all(file);
    for (const std::size_t keep : {whole.size() - 1, whole.size() - 150, whole.size() / 2}) {
      const fs::path part = cut / file.filename();
      std::ofstream(part, std::ios::binary) << whole.substr(0, keep);
      EXPECT_GT(failures_of([&] { expect_complete_outputs(cut, true); }), 0u) << keep << " bytes";
      fs::remove(part);
    }
  }
  write_file_atomically(cut / "summary.json", read_all(out / "summary.json"));
  EXPECT_GT(failures_of([&] { expect_complete_outputs(cut, true); }), 0u) << "success claimed";
}

}  // namespace
}  // namespace meniscus
