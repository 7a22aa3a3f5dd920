// Line / scatter plots (io/plot.hpp): the PNG file and its size, and that data land where the
// axes say: a marker's pixel carries its series' colour, on linear and log axes.
#include "meniscus/io/plot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "io_test_support.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

std::uint32_t big_endian_u32(const std::string& bytes, std::size_t at) {
  return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
         (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) |
         std::uint32_t(std::uint8_t(bytes[at + 3]));
}

Rgb to_bytes(const Eigen::Vector3d& c) {
  return {static_cast<std::uint8_t>(c[0] * 255 + 0.5), static_cast<std::uint8_t>(c[1] * 255 + 0.5),
          static_cast<std::uint8_t>(c[2] * 255 + 0.5)};
}

void expect_colour(const RgbImage& image, const Eigen::Vector2d& at, const Rgb& want,
                   const std::string& what) {
  ASSERT_TRUE(at.allFinite()) << what;
  const Rgb got = image.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 2) << what << " channel " << k;
}

PlotSpec two_series(bool log) {
  PlotSpec spec;
  spec.title = "test plot";
  spec.x_label = "x";
  spec.y_label = "y";
  spec.log_x = spec.log_y = log;
  PlotSeries line{"line", {1, 10, 100, 1000}, {1e-1, 1e-2, 1e-3, 1e-4}, PlotSeries::kLineMarkers};
  line.colour = 0;
  PlotSeries dots{"dots", {3, 300}, {3e-2, 2e-4}, PlotSeries::kMarkers};
  dots.colour = 1;
  dots.marker = 1;  // squares: the centre pixel is well inside
  spec.series = {line, dots};
  return spec;
}

TEST(PlotWriter, WritesAPngOfTheRequestedSize) {
  io_test::TempDir dir;
  PlotSpec spec = two_series(true);
  spec.width = 640;
  spec.height = 410;
  const auto path = dir / "plot.png";
  write_plot_png(path, spec);
  const std::string bytes = io_test::read_all(path);
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(big_endian_u32(bytes, 16), 640u);
  EXPECT_EQ(big_endian_u32(bytes, 20), 410u);
  EXPECT_FALSE(std::filesystem::exists(temporary_path_for(path)));
  EXPECT_EQ(bytes, plot_png_document(spec));  // deterministic
}

TEST(PlotRender, MarkersAreColouredAtTheirDataLocation) {
  for (const bool log : {false, true}) {
    const PlotSpec spec = two_series(log);
    const RgbImage image = render_plot(spec);
    ASSERT_EQ(image.width, spec.width);
    ASSERT_EQ(image.height, spec.height);
    const std::string axes = log ? "log" : "linear";
    expect_colour(image, plot_to_pixel(spec, 3, 3e-2), to_bytes(plot_colour(1)), axes + " dot");
    expect_colour(image, plot_to_pixel(spec, 300, 2e-4), to_bytes(plot_colour(1)), axes + " dot");
    expect_colour(image, plot_to_pixel(spec, 10, 1e-2), to_bytes(plot_colour(0)), axes + " line");
    // Far from any series and off the grid lines: background.
    const Eigen::Vector2d empty = plot_to_pixel(spec, log ? 150 : 150, log ? 0.07 : 0.07);
    expect_colour(image, empty, {255, 255, 255}, axes + " background");
  }
}

TEST(PlotRender, LogAxesSpaceDecadesEquallyAndSkipNonPositiveData) {
  PlotSpec spec = two_series(true);
  const double a = plot_to_pixel(spec, 1, 1e-2).x(), b = plot_to_pixel(spec, 10, 1e-2).x(),
               c = plot_to_pixel(spec, 100, 1e-2).x();
  EXPECT_NEAR(b - a, c - b, 1e-9);
  EXPECT_GT(b, a);
  // y up: a smaller value is lower in the picture.
  EXPECT_GT(plot_to_pixel(spec, 10, 1e-3).y(), plot_to_pixel(spec, 10, 1e-2).y());
  EXPECT_TRUE(std::isnan(plot_to_pixel(spec, 0.0, 1e-2).x()));
  // A zero and a NaN in the data break the line but do not stop the plot.
  spec.series[0].y[1] = 0.0;
  spec.series[0].y[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(render_plot(spec));
}

TEST(PlotRender, FixedLimitsAreHonouredAndBadSizesRejected) {
  PlotSpec spec = two_series(false);
  spec.x_min = 0.0;
  spec.x_max = 2000.0;
  EXPECT_NEAR(plot_to_pixel(spec, 1000.0, 0.0).x(),
              0.5 * (plot_to_pixel(spec, 0.0, 0.0).x() + plot_to_pixel(spec, 2000.0, 0.0).x()),
              1e-9);
  spec.width = 10;
  EXPECT_THROW(render_plot(spec), std::invalid_argument);
  PlotSpec empty;  // no data at all: an empty frame, no failure
  EXPECT_NO_THROW(render_plot(empty));
}

}  // namespace
}  // namespace meniscus
