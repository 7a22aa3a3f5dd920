// The .vtu writer, checked by parsing the file back the way a VTK reader does: header XML for
// names, types and offsets, then the raw appended blocks.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/vtu_writer.hpp"

namespace meniscus {
namespace {

struct AppendedArray {
  std::string type;
  int components = 1;
  std::string bytes;  // payload after the UInt64 count

  template <class T>
  T at(std::size_t k) const {
    T v;
    std::memcpy(&v, bytes.data() + k * sizeof(T), sizeof(T));
    return v;
  }
};

struct ParsedVtu {
  std::string header;  // up to <AppendedData>
  std::size_t points = 0, cells = 0;
  std::map<std::string, AppendedArray> arrays;
  std::map<std::string, std::string> ascii_fields;  // FieldData name -> text
};

std::map<std::string, std::string> attributes(const std::string& element) {
  std::map<std::string, std::string> out;
  static const std::regex kAttribute(R"re((\w+)="([^"]*)")re");
  for (std::sregex_iterator it(element.begin(), element.end(), kAttribute), end; it != end; ++it) {
    out[(*it)[1]] = (*it)[2];
  }
  return out;
}

ParsedVtu parse_vtu(const std::string& doc) {
  ParsedVtu p;
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const std::size_t appended = doc.find(marker);
  EXPECT_NE(appended, std::string::npos);
  p.header = doc.substr(0, appended);
  const std::size_t underscore = doc.find('_', appended + marker.size());
  EXPECT_NE(underscore, std::string::npos);
  const std::size_t base = underscore + 1;

  static const std::regex kPiece(R"re(<Piece NumberOfPoints="(\d+)" NumberOfCells="(\d+)">)re");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(p.header, m, kPiece));
  p.points = std::stoull(m[1]);
  p.cells = std::stoull(m[2]);

  static const std::regex kAppended(R"re(<DataArray [^>]*format="appended"[^>]*/>)re");
  std::size_t end_of_blocks = base;
  for (std::sregex_iterator it(p.header.begin(), p.header.end(), kAppended), end; it != end; ++it) {
    const auto a = attributes(it->str());
    const std::size_t start = base + std::stoull(a.at("offset"));
    std::uint64_t count = 0;
    std::memcpy(&count, doc.data() + start, sizeof(count));
    AppendedArray array;
    array.type = a.at("type");
    array.components = std::stoi(a.at("NumberOfComponents"));
    array.bytes = doc.substr(start + 8, count);
    EXPECT_EQ(array.bytes.size(), count) << a.at("Name") << " runs past the end";
    end_of_blocks = std::max<std::size_t>(end_of_blocks, start + 8 + count);
    EXPECT_TRUE(p.arrays.emplace(a.at("Name"), array).second) << "duplicate " << a.at("Name");
  }
  // The last block ends exactly where the closing tags begin.
  EXPECT_EQ(doc.substr(end_of_blocks), "\n  </AppendedData>\n</VTKFile>\n");

  static const std::regex kAscii(
      R"re(<DataArray type="(\w+)" Name="(\w+)" NumberOfTuples="1" format="ascii">([^<]*)</DataArray>)re");
  for (std::sregex_iterator it(p.header.begin(), p.header.end(), kAscii), end; it != end; ++it) {
    p.ascii_fields[(*it)[2]] = (*it)[3];
  }
  return p;
}

// VTK ascii String arrays: character codes, each string ended by 0.
std::string decode_vtk_string(const std::string& codes) {
  std::istringstream in(codes);
  std::string out;
  int c = 0;
  while (in >> c && c != 0) out += static_cast<char>(c);
  return out;
}

std::size_t type_bytes(const std::string& type) { return type == "UInt8" ? 1 : 8; }

template <int Dim>
void check_vec3(const AppendedArray& a, std::size_t i, const Vec<Dim>& expected, const char* name) {
  ASSERT_EQ(a.components, 3) << name;
  for (int d = 0; d < 3; ++d) {
    const double want = d < Dim ? expected[d] : 0.0;
    EXPECT_EQ(a.at<double>(3 * i + d), want) << name << " particle " << i << " component " << d;
  }
}

template <int Dim>
void check_round_trip(std::size_t owned, std::size_t ghosts) {
  const auto store = io_test::random_store<Dim>(owned, ghosts);
  const FrameInfo info{1.0 / 3.0 * 1e-3, 420, "drop -- \"test\" <1>"};
  const std::string doc = vtu_document(store, info);
  const ParsedVtu p = parse_vtu(doc);

  EXPECT_EQ(doc.rfind("<?xml version=\"1.0\"?>\n", 0), 0u);
  EXPECT_NE(p.header.find("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                          "byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_EQ(p.points, owned);
  EXPECT_EQ(p.cells, owned);

  // Every array is there, with the declared type and one tuple per owned particle.
  const std::map<std::string, std::pair<std::string, int>> expected_arrays = {
      {"velocity", {"Float64", 3}}, {"density", {"Float64", 1}},    {"pressure", {"Float64", 1}},
      {"surface", {"UInt8", 1}},    {"normal", {"Float64", 3}},     {"curvature", {"Float64", 1}},
      {"exposure", {"Float64", 1}},
      {"force", {"Float64", 3}},    {"body_force", {"Float64", 3}}, {"id", {"Int64", 1}},
      {"Points", {"Float64", 3}},   {"connectivity", {"Int64", 1}}, {"offsets", {"Int64", 1}},
      {"types", {"UInt8", 1}}};
  ASSERT_EQ(p.arrays.size(), expected_arrays.size());
  for (const auto& [name, spec] : expected_arrays) {
    ASSERT_TRUE(p.arrays.count(name)) << name;
    const AppendedArray& a = p.arrays.at(name);
    EXPECT_EQ(a.type, spec.first) << name;
    EXPECT_EQ(a.components, spec.second) << name;
    EXPECT_EQ(a.bytes.size(), owned * spec.second * type_bytes(spec.first)) << name;
  }

  for (std::size_t i = 0; i < owned; ++i) {
    check_vec3<Dim>(p.arrays.at("Points"), i, store.position[i], "Points");
    check_vec3<Dim>(p.arrays.at("velocity"), i, store.velocity[i], "velocity");
    check_vec3<Dim>(p.arrays.at("normal"), i, store.normal[i], "normal");
    check_vec3<Dim>(p.arrays.at("body_force"), i, store.body_force[i], "body_force");
    const Vec<Dim> force = store.mass[i] * store.acceleration[i];
    check_vec3<Dim>(p.arrays.at("force"), i, force, "force");
    EXPECT_EQ(p.arrays.at("density").at<double>(i), store.density[i]);
    EXPECT_EQ(p.arrays.at("pressure").at<double>(i), store.pressure[i]);
    EXPECT_EQ(p.arrays.at("curvature").at<double>(i), store.curvature[i]);
    EXPECT_EQ(p.arrays.at("exposure").at<double>(i), store.exposure[i]);
    EXPECT_EQ(p.arrays.at("surface").at<std::uint8_t>(i), store.surface[i]);
    EXPECT_EQ(p.arrays.at("id").at<std::int64_t>(i), store.id[i]);
    // One VTK_VERTEX cell per particle.
    EXPECT_EQ(p.arrays.at("connectivity").at<std::int64_t>(i), static_cast<std::int64_t>(i));
    EXPECT_EQ(p.arrays.at("offsets").at<std::int64_t>(i), static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(p.arrays.at("types").at<std::uint8_t>(i), 1);
  }

  // Frame time and provenance.
  ASSERT_TRUE(p.ascii_fields.count("TimeValue"));
  EXPECT_EQ(std::stod(p.ascii_fields.at("TimeValue")), info.time);  // 17 digits: exact
  EXPECT_EQ(p.ascii_fields.at("Step"), "420");
  EXPECT_EQ(decode_vtk_string(p.ascii_fields.at("CaseName")), info.case_name);
  EXPECT_EQ(decode_vtk_string(p.ascii_fields.at("MeniscusVersion")), kVersion);
  EXPECT_EQ(decode_vtk_string(p.ascii_fields.at("GitRevision")), kGitRevision);
  EXPECT_EQ(decode_vtk_string(p.ascii_fields.at("BuildType")), kBuildType);
  // The human-readable comment must stay a valid XML comment despite the "--" in the name.
  const std::size_t open = p.header.find("<!--");
  const std::size_t close = p.header.find("-->");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  const std::string comment = p.header.substr(open + 4, close - open - 4);
  EXPECT_EQ(comment.find("--"), std::string::npos) << comment;
  EXPECT_NE(comment.find(kGitRevision), std::string::npos);
}

TEST(VtuWriter, RoundTrip2D) { check_round_trip<2>(37, 5); }
TEST(VtuWriter, RoundTrip3D) { check_round_trip<3>(64, 9); }
TEST(VtuWriter, EmptyStore2D) { check_round_trip<2>(0, 0); }
TEST(VtuWriter, EmptyStore3D) { check_round_trip<3>(0, 3); }

TEST(VtuWriter, WriteVtuIsAtomic) {
  io_test::TempDir dir;
  const auto store = io_test::random_store<3>(10, 0);
  const FrameInfo info{0.5, 3, "c"};
  write_vtu(dir / "f.vtu", store, info);
  EXPECT_EQ(io_test::read_all(dir / "f.vtu"), vtu_document(store, info));
  EXPECT_FALSE(std::filesystem::exists(dir / "f.vtu.tmp"));
  EXPECT_THROW(write_vtu(dir / "missing" / "f.vtu", store, info), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

// Timing, not correctness: run with --gtest_also_run_disabled_tests.
TEST(VtuWriter, DISABLED_MillionParticlesTiming) {
  const auto store = io_test::random_store<3>(1'000'000, 0);
  const auto start = std::chrono::steady_clock::now();
  const std::string doc = vtu_document(store, FrameInfo{0.0, 0, "timing"});
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  std::printf("vtu_document: 10^6 particles, %.1f MB in %.3f s\n", doc.size() / 1e6, took.count());
  EXPECT_LT(took.count(), 1.0);
}

}  // namespace
}  // namespace meniscus
