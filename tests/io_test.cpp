// Atomic files, CSV frames, .pvd series and summary.json.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/csv_frame_writer.hpp"
#include "meniscus/io/process_stats.hpp"
#include "meniscus/io/pvd_writer.hpp"
#include "meniscus/io/summary_json.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using io_test::read_all;
using io_test::TempDir;

// Runs `write` expecting IoError; checks the message names the path and that neither the file
// nor its temporary exists afterwards.
template <class Write>
void expect_clean_failure(const fs::path& path, Write write, const std::string& reason = "") {
  try {
    write();
    FAIL() << "no IoError for " << path;
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("cannot write " + path.string() + ": "), std::string::npos)
        << e.what();
    if (!reason.empty()) {
      EXPECT_EQ(e.reason(), reason) << e.what();
    }
  }
  std::error_code ec;
  EXPECT_FALSE(fs::exists(path, ec) && fs::is_regular_file(path, ec)) << path;
  EXPECT_FALSE(fs::exists(temporary_path_for(path), ec)) << temporary_path_for(path);
}

// ---------------------------------------------------------------------------------------------
// Atomic whole-file writes

TEST(AtomicFile, WritesThenReplacesWithoutLeavingTemporary) {
  TempDir dir;
  const fs::path path = dir / "out.txt";
  write_file_atomically(path, "first version, longer\n");
  EXPECT_EQ(read_all(path), "first version, longer\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read_all(path), "second\n");
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  EXPECT_EQ(temporary_path_for(path), dir / "out.txt.tmp");
}

TEST(AtomicFile, WritesBinaryAndEmptyContent) {
  TempDir dir;
  const std::string binary("a\0b\xff\n", 5);
  write_file_atomically(dir / "bin", binary);
  EXPECT_EQ(read_all(dir / "bin"), binary);
  write_file_atomically(dir / "empty", "");
  EXPECT_TRUE(fs::exists(dir / "empty"));
  EXPECT_EQ(fs::file_size(dir / "empty"), 0u);
}

TEST(AtomicFile, RelativePathInCurrentFolder) {
  TempDir dir;
  const fs::path previous = fs::current_path();
  fs::current_path(dir.path());
  EXPECT_NO_THROW(write_file_atomically("plain.txt", "x"));
  fs::current_path(previous);
  EXPECT_EQ(read_all(dir / "plain.txt"), "x");
}

TEST(AtomicFile, MissingFolderThrowsNamingPathAndLeavesNothing) {
  TempDir dir;
  const fs::path path = dir / "no_such_folder" / "frame_000001.vtu";
  expect_clean_failure(
      path, [&] { write_file_atomically(path, "data"); }, "No such file or directory");
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
}

TEST(AtomicFile, MessageFormat) {
  const IoError e("out/frame.vtu", "No space left on device");
  EXPECT_STREQ(e.what(), "cannot write out/frame.vtu: No space left on device");
  const IoError r("run.pvd", "bad", "read");
  EXPECT_STREQ(r.what(), "cannot read run.pvd: bad");
}

TEST(AtomicFile, FileInPlaceOfFolderThrows) {
  TempDir dir;
  write_file_atomically(dir / "blocker", "i am a file");
  const fs::path path = dir / "blocker" / "summary.json";
  expect_clean_failure(
      path, [&] { write_file_atomically(path, "{}"); }, "Not a directory");
  EXPECT_EQ(read_all(dir / "blocker"), "i am a file");
}

TEST(AtomicFile, UnwritableProcLocationThrows) {
  // Root can write almost anywhere, but not create files in /proc.
  const fs::path path = "/proc/meniscus_io_test.vtu";
  expect_clean_failure(path, [&] { write_file_atomically(path, "data"); });
}

TEST(AtomicFile, FailedRenameRemovesTemporaryAndKeepsTarget) {
  // The target is a non-empty folder: the data is written, but rename() must fail.
  TempDir dir;
  const fs::path path = dir / "occupied";
  fs::create_directories(path / "inside");
  try {
    write_file_atomically(path, "data");
    FAIL() << "rename over a folder succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
  }
  EXPECT_TRUE(fs::is_directory(path / "inside"));
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
}

// Child side of FailureMidWriteKeepsPreviousFile; returns the exit code (0: all good).
int write_under_file_size_limit(const fs::path& dir, const fs::path& path) {
  write_file_atomically(path, "previous complete frame\n");
  ::signal(SIGXFSZ, SIG_IGN);  // get EFBIG from write() instead of being killed
  const rlimit limit{4096, 4096};
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) return 2;
  bool ok = false;
  try {
    write_file_atomically(path, std::string(1 << 20, 'x'));
    std::fprintf(stderr, "no IoError\n");
  } catch (const IoError& e) {
    ok = e.path() == path && e.reason() == "File too large";
    if (!ok) std::fprintf(stderr, "unexpected: %s\n", e.what());
  }
  if (fs::exists(temporary_path_for(path))) {
    std::fprintf(stderr, "temporary left behind\n");
    ok = false;
  }
  if (read_all(path) != "previous complete frame\n") {
    std::fprintf(stderr, "previous file damaged\n");
    ok = false;
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);  // the child exits before ~TempDir
  return ok ? 0 : 1;
}

// A write that fails half way (here: the file-size limit, which behaves like a full disk) must
// remove the partial temporary and leave the previous complete file in place. Runs in a child
// process because the limit applies to the whole process.
TEST(AtomicFile, FailureMidWriteKeepsPreviousFile) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  TempDir dir;
  EXPECT_EXIT(std::_Exit(write_under_file_size_limit(dir.path(), dir / "frame.vtu")),
              ::testing::ExitedWithCode(0), "");
}

// ---------------------------------------------------------------------------------------------
// Append files (diagnostics.csv)

TEST(AtomicAppendFile, AppendsAcrossReopen) {
  TempDir dir;
  const fs::path path = dir / "diagnostics.csv";
  {
    AppendFile f(path);
    f.append("step,time\n");
    f.append("0,0\n");
    f.flush();
    EXPECT_EQ(read_all(path), "step,time\n0,0\n");  // visible after flush, before close
  }
  AppendFile again(path);
  again.append("1,0.5\n");
  again.close();
  EXPECT_EQ(read_all(path), "step,time\n0,0\n1,0.5\n");
  EXPECT_NO_THROW(again.close());
  EXPECT_THROW(again.append("x"), IoError);
}

TEST(AtomicAppendFile, MoveKeepsTheOpenFile) {
  TempDir dir;
  AppendFile a(dir / "d.csv");
  AppendFile b = std::move(a);
  b.append("row\n");
  b.flush();
  EXPECT_EQ(read_all(dir / "d.csv"), "row\n");
  EXPECT_EQ(b.path(), dir / "d.csv");
}

TEST(AtomicAppendFile, MissingFolderThrowsOnOpen) {
  TempDir dir;
  const fs::path path = dir / "missing" / "diagnostics.csv";
  try {
    AppendFile f(path);
    FAIL() << "opened " << path;
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + path.string() + ": No such file or directory");
  }
  EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------------------------------------------
// CSV frames

std::vector<std::vector<std::string>> split_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << text;
  return v;
}

template <int Dim>
void check_csv_round_trip() {
  const auto store = io_test::random_store<Dim>(50, 5);
  const std::string text = csv_frame(store);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto rows = split_csv(text);
  ASSERT_EQ(rows.size(), 1 + store.owned);  // ghosts are not written
  const std::size_t columns = Dim == 2 ? 12 : 15;
  for (std::size_t i = 0; i < store.owned; ++i) {
    const auto& r = rows[i + 1];
    ASSERT_EQ(r.size(), columns) << "row " << i;
    std::size_t c = 0;
    EXPECT_EQ(std::stoll(r[c++]), store.id[i]);
    for (int d = 0; d < Dim; ++d) EXPECT_EQ(number(r[c++]), store.position[i][d]);
    for (int d = 0; d < Dim; ++d) EXPECT_EQ(number(r[c++]), store.velocity[i][d]);
    EXPECT_EQ(number(r[c++]), store.density[i]);
    EXPECT_EQ(number(r[c++]), store.pressure[i]);
    EXPECT_EQ(r[c++], store.surface[i] ? "1" : "0");
    EXPECT_EQ(number(r[c++]), store.curvature[i]);
    for (int d = 0; d < Dim; ++d) EXPECT_EQ(number(r[c++]), store.normal[i][d]);
    EXPECT_EQ(number(r[c++]), store.exposure[i]);
  }
}

TEST(CsvFrame, Header2D) {
  const auto text = csv_frame(io_test::random_store<2>(1, 0));
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "id,x,y,vx,vy,density,pressure,surface,curvature,nx,ny,exposure");
}

TEST(CsvFrame, Header3D) {
  const auto text = csv_frame(io_test::random_store<3>(1, 0));
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "id,x,y,z,vx,vy,vz,density,pressure,surface,curvature,nx,ny,nz,exposure");
}

TEST(CsvFrame, ValuesRoundTripExactly2D) { check_csv_round_trip<2>(); }
TEST(CsvFrame, ValuesRoundTripExactly3D) { check_csv_round_trip<3>(); }

TEST(CsvFrame, SeventeenSignificantDigits) {
  ParticleStore<2> s;
  s.add(Vec<2>(0.1, 1.0 / 3.0), Vec<2>::Zero(), 1.0, 1000.0, 0);
  const auto rows = split_csv(csv_frame(s));
  EXPECT_EQ(rows[1][1], "0.10000000000000001");
  EXPECT_EQ(rows[1][2], "0.33333333333333331");
}

TEST(CsvFrame, EmptyStoreIsHeaderOnly) {
  EXPECT_EQ(csv_frame(ParticleStore<3>{}),
            "id,x,y,z,vx,vy,vz,density,pressure,surface,curvature,nx,ny,nz,exposure\n");
}

TEST(CsvFrame, WriteIsAtomicAndMatchesDocument) {
  TempDir dir;
  const auto store = io_test::random_store<3>(20, 2);
  write_csv_frame(dir / "frame.csv", store);
  EXPECT_EQ(read_all(dir / "frame.csv"), csv_frame(store));
  const fs::path bad = dir / "missing" / "frame.csv";
  expect_clean_failure(bad, [&] { write_csv_frame(bad, store); });
}

// ---------------------------------------------------------------------------------------------
// .pvd series

TEST(PvdSeries, WritesCollectionAndReadsItBack) {
  TempDir dir;
  PvdSeries series(dir / "run.pvd");
  series.add(0.0, "frames/frame_000000.vtu");
  series.add(0.1 + 0.2, "frames/frame_000001.vtu");  // not exactly representable in decimal
  series.add(2.5e-3, "frames/a&b <c>.vtu");
  series.write();

  const std::string text = read_all(dir / "run.pvd");
  EXPECT_NE(text.find("<VTKFile type=\"Collection\" version=\"1.0\""), std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" "
                      "file=\"frames/frame_000000.vtu\"/>"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("file=\"frames/a&amp;b &lt;c&gt;.vtu\""), std::string::npos) << text;
  EXPECT_EQ(text, series.document());

  const PvdSeries back = PvdSeries::read(dir / "run.pvd");
  ASSERT_EQ(back.entries().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back.entries()[k].time, series.entries()[k].time);  // exact
    EXPECT_EQ(back.entries()[k].file, series.entries()[k].file);
  }
  EXPECT_EQ(back.path(), dir / "run.pvd");
}

TEST(PvdSeries, RewriteListsOnlyAddedFrames) {
  TempDir dir;
  PvdSeries series(dir / "run.pvd");
  series.write();  // empty collection is valid
  EXPECT_TRUE(PvdSeries::read(dir / "run.pvd").entries().empty());
  for (int k = 0; k < 4; ++k) {
    series.add(k * 1e-3, fmt::format("f{}.vtu", k));
    series.write();
    EXPECT_EQ(PvdSeries::read(dir / "run.pvd").entries().size(), static_cast<std::size_t>(k + 1));
  }
  series.drop_after(1e-3);
  ASSERT_EQ(series.entries().size(), 2u);
  EXPECT_EQ(series.entries().back().file, "f1.vtu");
}

TEST(PvdSeries, ReadToleratesWhitespaceAndAttributeOrder) {
  TempDir dir;
  write_file_atomically(dir / "hand.pvd",
                        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n<Collection>\n"
                        "<DataSet part=\"0\"\n   file = 'b.vtu'   timestep=\"1.5e-3\" />\n"
                        "<DataSet timestep=\"2\" file=\"profile/c.vtu\"/>\n"
                        "</Collection></VTKFile>\n");
  const auto series = PvdSeries::read(dir / "hand.pvd");
  ASSERT_EQ(series.entries().size(), 2u);
  EXPECT_EQ(series.entries()[0].time, 1.5e-3);
  EXPECT_EQ(series.entries()[0].file, "b.vtu");
  EXPECT_EQ(series.entries()[1].file, "profile/c.vtu");
}

TEST(PvdSeries, ReadErrorsNameTheFile) {
  TempDir dir;
  EXPECT_THROW(PvdSeries::read(dir / "missing.pvd"), IoError);
  write_file_atomically(dir / "bad.pvd",
                        "<VTKFile type=\"Collection\"><DataSet timestep=\"x1\" file=\"a\"/>");
  try {
    PvdSeries::read(dir / "bad.pvd");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read " + (dir / "bad.pvd").string()),
              std::string::npos);
  }
  write_file_atomically(dir / "nofile.pvd",
                        "<VTKFile type=\"Collection\"><DataSet timestep=\"1\"/>");
  EXPECT_THROW(PvdSeries::read(dir / "nofile.pvd"), IoError);
  write_file_atomically(dir / "other.vtu", "<VTKFile type=\"UnstructuredGrid\">");
  EXPECT_THROW(PvdSeries::read(dir / "other.vtu"), IoError);
}

TEST(PvdSeries, WriteFailureThrows) {
  TempDir dir;
  PvdSeries series(dir / "missing" / "run.pvd");
  series.add(0.0, "a.vtu");
  expect_clean_failure(series.path(), [&] { series.write(); });
}

// ---------------------------------------------------------------------------------------------
// summary.json and process statistics

RunSummary example_summary() {
  RunSummary s;
  s.case_name = "drop_2d";
  s.source = "cases/drop_2d.toml";
  s.dimension = 2;
  s.particles = 12345;
  s.steps = 678;
  s.simulated_time = 1.25e-3;
  s.wall_seconds = 3.5;
  s.particle_steps_per_second = 12345.0 * 678 / 3.5;
  s.threads = 4;
  s.peak_rss_bytes = 123456789;
  s.mass_drift = 1e-15;
  s.volume_drift = -2.5e-4;
  s.extra = {{"laplace_pressure_error", 0.012}, {"oscillation", {{"period", 1e-3}}}};
  return s;
}

TEST(SummaryJson, HasEveryKeyAndProvenance) {
  const nlohmann::json j = summary_json(example_summary());
  for (const char* key :
       {"particles", "steps", "simulated_time", "wall_seconds", "particle_steps_per_second",
        "threads", "peak_rss_bytes", "mass_drift", "volume_drift", "version", "git_revision",
        "build_type", "case_name", "dimension", "source"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["particles"], 12345);
  EXPECT_EQ(j["steps"], 678);
  EXPECT_EQ(j["version"], kVersion);
  EXPECT_EQ(j["git_revision"], kGitRevision);
  EXPECT_EQ(j["build_type"], kBuildType);
  EXPECT_EQ(j["case_name"], "drop_2d");
  EXPECT_EQ(j["volume_drift"].get<double>(), -2.5e-4);
  EXPECT_EQ(j["laplace_pressure_error"].get<double>(), 0.012);  // extra at top level
  EXPECT_EQ(j["oscillation"]["period"].get<double>(), 1e-3);
}

TEST(SummaryJson, ExtraMustNotShadowStandardKeys) {
  RunSummary s = example_summary();
  s.extra = {{"steps", 1}};
  EXPECT_THROW(summary_json(s), std::invalid_argument);
  s.extra = nlohmann::json::array({1, 2});
  EXPECT_THROW(summary_json(s), std::invalid_argument);
  s.extra = nullptr;
  EXPECT_NO_THROW(summary_json(s));
}

TEST(SummaryJson, WrittenPrettyAndAtomically) {
  TempDir dir;
  RunSummary s = example_summary();
  s.mass_drift = std::numeric_limits<double>::quiet_NaN();
  write_summary_json(dir / "summary.json", s);
  const std::string text = read_all(dir / "summary.json");
  EXPECT_NE(text.find("\n  \"particles\": 12345"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["mass_drift"].is_null());  // JSON has no NaN
  EXPECT_EQ(j["threads"], 4);
  const fs::path bad = dir / "missing" / "summary.json";
  expect_clean_failure(bad, [&] { write_summary_json(bad, s); });
}

TEST(SummaryProcessStats, PeakRssIsPlausible) {
  const std::size_t now = current_rss_bytes();
  const std::size_t peak = peak_rss_bytes();  // read second: the peak cannot be below `now`
  EXPECT_GT(peak, 1u << 20);                  // a running test binary uses more than 1 MiB
  EXPECT_LT(peak, std::size_t{1} << 40);
  EXPECT_GE(peak, now);        // high-water mark
  EXPECT_EQ(peak % 1024, 0u);  // reported in kB
}

}  // namespace
}  // namespace meniscus
