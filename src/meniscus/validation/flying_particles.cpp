#include "meniscus/validation/flying_particles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <span>
#include <sstream>

#include "meniscus/io/atomic_file.hpp"
#include "meniscus/neighbours/cell_list.hpp"
#include "meniscus/io/csv_fields.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;


template <int Dim>
FlyingParticles count(const FramePositions& frame, double radius) {
  FlyingParticles f;
  f.particles = frame.size();
  f.radius = radius;
  std::vector<Vec<Dim>> x(f.particles);
  for (std::size_t i = 0; i < f.particles; ++i) {
    for (int d = 0; d < Dim; ++d)
      x[i][d] = frame.coordinates[i * Dim + static_cast<std::size_t>(d)];
  }
  std::vector<double> nearest(f.particles, std::numeric_limits<double>::infinity());
  bool searched = false;
  if (f.particles > 0) {
    try {
      CellList<Dim> cells;
      cells.build(std::span<const Vec<Dim>>(x), x.size(), radius);
      for (std::size_t i = 0; i < x.size(); ++i) {
        for (const std::uint32_t j : cells.neighbours(i))
          nearest[i] = std::min(nearest[i], (x[i] - x[j]).norm());
      }
      searched = true;
    } catch (const std::runtime_error&) {
      // The grid would be too large: particles spread very far. Brute force instead.
    }
    if (!searched) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        for (std::size_t j = i + 1; j < x.size(); ++j) {
          const double r = (x[i] - x[j]).norm();
          if (r < radius) {
            nearest[i] = std::min(nearest[i], r);
            nearest[j] = std::min(nearest[j], r);
          }
        }
      }
    }
  }
  for (const double r : nearest) {
    if (!(r < radius)) {
      ++f.flying;
    } else if (!(r <= f.max_nearest_distance)) {  // NaN so far takes the first
      f.max_nearest_distance = r;
    }
  }
  return f;
}

}  // namespace

FramePositions parse_frame_positions(std::string_view text, const fs::path& file) {
  const auto error = [&](const std::string& what) {
    return FrameFormatError(file.string() + ": " + what);
  };
  FramePositions frame;
  std::size_t line_number = 0, start = 0;
  std::vector<std::string> names;
  int columns[3] = {-1, -1, -1};
  int surface_column = -1;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::string_view line =
        text.substr(start, (end == std::string_view::npos ? text.size() : end) - start);
    start = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    if (trim_field(line).empty()) continue;
    const auto fields = split_csv_fields(line);
    if (names.empty()) {
      for (const auto f : fields) names.emplace_back(f);
      const char* axes[] = {"x", "y", "z"};
      for (int d = 0; d < 3; ++d) {
        const auto it = std::find(names.begin(), names.end(), axes[d]);
        if (it != names.end()) columns[d] = static_cast<int>(it - names.begin());
      }
      if (columns[0] < 0 || columns[1] < 0) {
        throw error(fmt::format("line {}: no {} column in the header", line_number,
                                columns[0] < 0 ? "x" : "y"));
      }
      frame.dimension = columns[2] >= 0 ? 3 : 2;
      const auto surface = std::find(names.begin(), names.end(), "surface");
      if (surface != names.end()) surface_column = static_cast<int>(surface - names.begin());
      continue;
    }
    if (fields.size() != names.size()) {
      throw error(
          fmt::format("line {}: {} fields, expected {}", line_number, fields.size(), names.size()));
    }
    for (int d = 0; d < frame.dimension; ++d) {
      const std::string_view field = fields[static_cast<std::size_t>(columns[d])];
      double v = 0.0;
      const auto [at, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
      if (field.empty() || ec != std::errc() || at != field.data() + field.size() ||
          !std::isfinite(v)) {
        throw error(fmt::format("line {}: column '{}': `{}` is not a finite number", line_number,
                                names[static_cast<std::size_t>(columns[d])], field));
      }
      frame.coordinates.push_back(v);
    }
    if (surface_column >= 0) {
      const std::string_view flag = fields[static_cast<std::size_t>(surface_column)];
      if (flag != "0" && flag != "1") {
        throw error(fmt::format("line {}: column 'surface': `{}` is not 0 or 1", line_number, flag));
      }
      frame.surface.push_back(flag == "1" ? 1 : 0);
    }
  }
  if (names.empty()) throw error("line 1: no header");
  return frame;
}

FramePositions read_frame_positions(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, std::strerror(errno), "read");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(file, "read error", "read");
  return parse_frame_positions(text.str(), file);
}

std::vector<fs::path> csv_frames(const fs::path& run_dir) {
  std::error_code ec;
  const fs::path frames = run_dir / "frames";
  std::vector<std::pair<long, fs::path>> numbered;
  if (fs::is_directory(frames, ec)) {
    for (const auto& entry : fs::directory_iterator(frames, ec)) {
      const fs::path& p = entry.path();
      if (p.extension() != ".csv") continue;
      const std::string stem = p.stem().string();
      long number = 0;
      const auto [at, err] = std::from_chars(stem.data(), stem.data() + stem.size(), number);
      if (stem.empty() || err != std::errc() || at != stem.data() + stem.size()) continue;
      numbered.emplace_back(number, p);
    }
  }
  std::sort(numbered.begin(), numbered.end());
  std::vector<fs::path> out;
  for (auto& [number, p] : numbered) out.push_back(std::move(p));
  return out;
}

FlyingParticles count_flying_particles(const FramePositions& frame, double spacing,
                                       double radius_in_spacings) {
  if (!(spacing > 0.0) || !(radius_in_spacings > 0.0)) {
    throw std::invalid_argument(
        fmt::format("flying particles: spacing {} and radius factor {} must be positive", spacing,
                    radius_in_spacings));
  }
  const double radius = spacing * radius_in_spacings;
  return frame.dimension == 3 ? count<3>(frame, radius) : count<2>(frame, radius);
}

}  // namespace meniscus
