// `meniscus validate-geometry --quick`: the report's files, its tables and that their numbers
// parse, and (lightly: Surface2DCurvature asserts it fully) the paper comparison at 62 and 125
// surface particles on the circle.
#include "meniscus/surface/geometry_validation.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "meniscus/surface/curvature_check.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;

int run_meniscus(const std::string& arguments, std::string& output) {
  const std::string command = std::string(MENISCUS_EXE) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer{};
  std::size_t got;
  while ((got = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    output.append(buffer.data(), got);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

// The cells of a markdown table row "| a | b |".
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) cells.push_back(trim(cell));
  return cells;
}

// The body rows of the table whose header line starts with `header`.
std::vector<std::vector<std::string>> table_after(const std::string& md,
                                                  const std::string& header) {
  std::vector<std::vector<std::string>> rows;
  const auto at = md.find(header);
  if (at == std::string::npos) return rows;
  std::stringstream in(md.substr(at));
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);  // |---|
  while (std::getline(in, line) && !line.empty() && line[0] == '|') rows.push_back(cells_of(line));
  return rows;
}

// A number at the start of a cell ("1.773e+01 (64)" -> 17.73); fails the test if none.
double number(const std::string& cell) {
  std::size_t used = 0;
  double v = 0.0;
  EXPECT_NO_THROW(v = std::stod(cell, &used)) << "cell '" << cell << "'";
  EXPECT_GT(used, 0u) << cell;
  return v;
}

class GeometryValidationQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("meniscus_geometry_validation_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    output_ = new std::string;
    exit_code_ = run_meniscus("validate-geometry --quick --out " + dir_->string(), *output_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete output_;
  }
  static fs::path* dir_;
  static std::string* output_;
  static int exit_code_;
};
fs::path* GeometryValidationQuick::dir_ = nullptr;
std::string* GeometryValidationQuick::output_ = nullptr;
int GeometryValidationQuick::exit_code_ = -1;

TEST_F(GeometryValidationQuick, WritesTheReportFiles) {
  ASSERT_EQ(exit_code_, 0) << *output_;
  for (const char* name :
       {"geometry.md", "geometry.json", "curvature_error_2d.png", "curvature_error_3d.png"}) {
    EXPECT_TRUE(fs::exists(*dir_ / name)) << name;
    EXPECT_FALSE(fs::exists(*dir_ / (std::string(name) + ".tmp"))) << name;
  }
  for (const char* name : {"curvature_error_2d.png", "curvature_error_3d.png"}) {
    EXPECT_EQ(io_test::read_all(*dir_ / name).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
}

TEST_F(GeometryValidationQuick, MarkdownTablesHoldNumbers) {
  ASSERT_EQ(exit_code_, 0) << *output_;
  const std::string md = io_test::read_all(*dir_ / "geometry.md");
  EXPECT_NE(md.find("Quick mode"), std::string::npos);

  // Ours against the paper: at the quick counts, 62 (2D) and 1220 (3D).
  const auto comparison = table_after(md, "| dim | surface particles | paper | ours, paper method");
  ASSERT_EQ(comparison.size(), 2u);
  for (const auto& row : comparison) {
    ASSERT_EQ(row.size(), 7u);
    const double paper = number(row[2]), ours = number(row[3]), ratio = number(row[4]);
    EXPECT_NEAR(ratio, ours / paper, 1e-3);
    EXPECT_GT(number(row[5]), 0.0);  // high order
    EXPECT_GT(number(row[6]), 1.0);  // lattice: the staircase, O(1) and worse
  }
  EXPECT_EQ(comparison[0][0], "2D");
  EXPECT_EQ(number(comparison[0][1]), 62);

  // Orders: every series and the paper's own.
  const auto orders = table_after(md, "| series | counts | orders between successive counts |");
  ASSERT_EQ(orders.size(), 10u);  // 4 series + paper, per dimension
  for (const auto& row : orders) number(row[3]);
  EXPECT_NEAR(number(orders[0][3]), 2.0, 0.1);  // 2D shell paper: second order

  // The full series: 2 counts x 4 series per dimension.
  const auto series_2d = table_after(md, "| layout | reconstruction | N | surface |");
  ASSERT_EQ(series_2d.size(), 8u);
  for (const auto& row : series_2d) {
    ASSERT_EQ(row.size(), 16u);
    for (std::size_t k = 2; k < row.size(); ++k) number(row[k]);
  }

  // Jitter: 6 radii x 5 amplitudes, per dimension.
  const auto jitter = table_after(md, "| r/h | jitter | false | false (% of all)");
  ASSERT_EQ(jitter.size(), 30u);
  for (const auto& row : jitter) {
    ASSERT_EQ(row.size(), 8u);
    for (const auto& cell : row) EXPECT_GE(number(cell), 0.0);
  }
  EXPECT_NE(md.find("## 6. Cost per particle"), std::string::npos);
}

TEST_F(GeometryValidationQuick, JsonMatchesTheOptions) {
  ASSERT_EQ(exit_code_, 0) << *output_;
  const auto j = nlohmann::json::parse(io_test::read_all(*dir_ / "geometry.json"));
  EXPECT_TRUE(j["quick"].get<bool>());
  EXPECT_EQ(j["curvature"].size(), 8u);
  EXPECT_EQ(j["jitter"].size(), 2u);
  EXPECT_EQ(j["jitter"][0]["cells"].size(), 30u);
  const auto options = GeometryValidationOptions::quick_mode();
  EXPECT_EQ(j["options"]["counts_2d"].get<std::vector<std::size_t>>(), options.counts_2d);
  // Exact lattice, default radius: detection makes no mistake (jitter 0, r = 1).
  for (const auto& cell : j["jitter"][0]["cells"]) {
    if (cell["jitter"] == 0.0 && cell["radius"] == 1.0) {
      EXPECT_EQ(cell["false_surface"], 0);
      EXPECT_EQ(cell["missed_surface"], 0);
    }
  }
}

TEST(GeometryValidationPaper, CircleWithinThePapersValuesAt62And125) {
  // The paper prints 2.6e-3 and 6.3e-4: ours may not exceed them beyond their last digit.
  struct Printed {
    std::size_t n;
    double upper;  // printed value + half a unit of its last digit
  };
  for (const Printed p : {Printed{62, 2.65e-3}, Printed{125, 6.35e-4}}) {
    double printed = 0.0;
    for (const PaperPoint& q : paper_curvature_points())
      if (q.dimension == 2 && q.surface_particles == p.n) printed = q.max_rel_error;
    ASSERT_GT(printed, 0.0);
    EXPECT_LT(printed, p.upper);
    const CurvatureReport r = check_curvature<2>(Layout::kShell, p.n, Reconstruction::kPaper, 1.0);
    EXPECT_EQ(r.scored, p.n);
    EXPECT_LT(r.max_rel_error, p.upper) << p.n;
    EXPECT_GT(r.max_rel_error, 0.9 * printed) << p.n;  // the same method, not a better one
  }
}

}  // namespace
}  // namespace meniscus
