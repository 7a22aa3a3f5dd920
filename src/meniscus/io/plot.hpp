#pragma once
// Small line / scatter plots drawn with Cairo, for the validation reports (curvature error
// against particle count, frequency against sigma, aspect ratio against time): linear or
// logarithmic axes with 1-2-5 ticks (decades and 2, 5 minor ticks on log axes), a grid, a legend,
// and colours (Okabe-Ito, colour-blind safe, then grey) and marker shapes that differ per series.
//
// Points that cannot be drawn (non-finite, or not positive on a log axis) are skipped and break
// the line there. An axis range left at NaN is taken from the data: whole decades on a log axis,
// whole tick steps on a linear one.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "meniscus/core/eigen.hpp"
#include "meniscus/io/png_writer.hpp"  // RgbImage

namespace meniscus {

struct PlotSeries {
  enum Style { kLine, kMarkers, kLineMarkers };
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;
  Style style = kLineMarkers;
  int colour = -1;      // index into the palette (plot_colour); -1: the series' position
  int marker = -1;      // 0 circle, 1 square, 2 triangle up, 3 diamond, 4 triangle down, 5 plus,
                        // 6 cross; -1: the series' position
  bool hollow = false;  // outlined markers (e.g. reference data over computed data)
  bool dashed = false;  // dashed line (e.g. a slope guide)
};

struct PlotSpec {
  enum Legend { kTopRight, kTopLeft, kBottomLeft, kBottomRight, kNoLegend };
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  int width = 900, height = 600;  // pixels
  // Axis limits; NaN: from the data.
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  Legend legend = kTopRight;
  std::vector<PlotSeries> series;
};

// The palette: RGB in [0, 1]; any index, wrapping around.
Eigen::Vector3d plot_colour(int index);

// The rendered plot, 8-bit RGB, rows top to bottom.
RgbImage render_plot(const PlotSpec& spec);

// Where the data point (x, y) lands in the picture, in pixels from the top-left corner (NaN
// where it cannot be drawn). Uses the same axis ranges as render_plot.
Eigen::Vector2d plot_to_pixel(const PlotSpec& spec, double x, double y);

// The encoded PNG file.
std::string plot_png_document(const PlotSpec& spec);

// plot_png_document written atomically (write_file_atomically); IoError on failure,
// std::invalid_argument for a picture size outside 64..16384.
void write_plot_png(const std::filesystem::path& path, const PlotSpec& spec);

}  // namespace meniscus
