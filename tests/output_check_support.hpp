#pragma once
// Checks that a run folder holds only complete files under final names, as the fault tests and
// the restart tests need them: VTUs whose appended blocks all end where the header says, CSVs of
// whole rows, PNGs whose chunks check out, a .pvd naming frames that exist, summary.json parsing
// (and not claiming success for a failed run), checkpoints that verify, a case.toml that reads,
// no temporaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "io_test_support.hpp"
#include "meniscus/case/case_reader.hpp"
#include "meniscus/io/checkpoint_series.hpp"
#include "meniscus/io/pvd_writer.hpp"

namespace meniscus::output_check {

namespace fs = std::filesystem;
using io_test::read_all;

// Each appended block's byte count matches the points, and the last one ends at the closing tags.
inline void expect_complete_vtu(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const std::string doc = read_all(path);
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const std::size_t appended = doc.find(marker);
  ASSERT_NE(appended, std::string::npos);
  const std::size_t underscore = doc.find('_', appended + marker.size());
  ASSERT_NE(underscore, std::string::npos);
  const std::string header = doc.substr(0, appended);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(header, m, std::regex(R"re(<Piece NumberOfPoints="(\d+)")re")));
  const std::uint64_t points = std::stoull(m[1]);
  EXPECT_GT(points, 0u);
  static const std::regex kBlock(
      R"re(<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"/>)re");
  std::size_t end = underscore + 1, blocks = 0;
  for (std::sregex_iterator it(header.begin(), header.end(), kBlock), last; it != last; ++it) {
    const std::size_t at = underscore + 1 + std::stoull((*it)[4]);
    ASSERT_LE(at + 8, doc.size()) << (*it)[2];
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, doc.data() + at, sizeof(bytes));
    const std::uint64_t scalar = (*it)[1] == "UInt8" ? 1 : 8;
    EXPECT_EQ(bytes, points * std::stoull((*it)[3]) * scalar) << (*it)[2];
    end = std::max<std::size_t>(end, at + 8 + bytes);
    ++blocks;
  }
  EXPECT_GE(blocks, 10u);
  ASSERT_LE(end, doc.size());
  EXPECT_EQ(doc.substr(end), "\n  </AppendedData>\n</VTKFile>\n");
}

// Non-empty, newline-terminated, every row with the header's column count.
inline void expect_whole_rows(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const std::string text = read_all(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "last row cut short";
  std::size_t columns = 0, row = 0;
  for (std::size_t at = 0; at < text.size(); ++row) {
    std::size_t next = text.find('\n', at);
    if (next == std::string::npos) next = text.size();
    const std::string line = text.substr(at, next - at);
    const auto commas = static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
    if (row == 0) columns = commas;
    EXPECT_EQ(commas, columns) << "row " << row << ": " << line;
    EXPECT_EQ(line.find(",,"), std::string::npos) << "row " << row;
    at = next + 1;
  }
  EXPECT_GE(row, 2u);  // header and at least one row
}

inline std::uint32_t png_crc32(const char* data, std::size_t n) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<std::uint8_t>(data[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

inline std::uint32_t big_endian(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<std::uint8_t>(s[at + k]);
  return v;
}

// Signature, every chunk's CRC, IEND last and at the very end.
inline void expect_complete_png(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const std::string png = read_all(path);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::size_t at = 8;
  std::string type;
  while (at + 12 <= png.size()) {
    const std::uint32_t length = big_endian(png, at);
    ASSERT_LE(at + 12 + length, png.size()) << "chunk runs past the end";
    type = png.substr(at + 4, 4);
    EXPECT_EQ(png_crc32(png.data() + at + 4, 4 + length), big_endian(png, at + 8 + length)) << type;
    at += 12 + length;
    if (type == "IEND") break;
  }
  EXPECT_EQ(type, "IEND");
  EXPECT_EQ(at, png.size());
}

// Every file under `out` is complete; `failed`: the run did not succeed, so summary.json, if
// there is one, must not say it did.
inline void expect_complete_outputs(const fs::path& out, bool failed) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    const fs::path& p = entry.path();
    const std::string name = p.filename().string();
    EXPECT_FALSE(name.ends_with(".tmp")) << "temporary left behind: " << p;
    if (p.extension() == ".vtu") expect_complete_vtu(p);
    if (p.extension() == ".csv") expect_whole_rows(p);
    if (p.extension() == ".png") expect_complete_png(p);
    if (p.extension() == ".pvd") {
      try {
        const PvdSeries series = PvdSeries::read(p);
        for (const auto& e : series.entries()) {
          EXPECT_TRUE(fs::is_regular_file(out / e.file)) << p << " names missing " << e.file;
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    }
    if (name == "summary.json") {
      try {
        const auto j = nlohmann::json::parse(read_all(p));
        if (failed) {
          EXPECT_NE(j.value("status", ""), "complete") << p << " claims success";
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << p << ": " << e.what();
      }
    }
    if (p.extension() == ".checkpoint") {
      EXPECT_NO_THROW(read_checkpoint(p)) << p;
    }
    if (name == "case.toml") {
      EXPECT_NO_THROW(read_case_file(p)) << p;
    }
  }
}

}  // namespace meniscus::output_check
