#include "meniscus/io/plot.hpp"
#include "meniscus/io/cairo_image.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

// Okabe & Ito (2008), ordered so that the first few are the most distinct on white; their
// yellow is too pale for thin lines and is left out.
constexpr double kPalette[][3] = {
    {0.000, 0.447, 0.698},  // blue
    {0.835, 0.369, 0.000},  // vermillion
    {0.000, 0.620, 0.451},  // bluish green
    {0.800, 0.475, 0.655},  // reddish purple
    {0.902, 0.624, 0.000},  // orange
    {0.337, 0.706, 0.914},  // sky blue
    {0.000, 0.000, 0.000},  // black
    {0.500, 0.500, 0.500},  // grey, for guides
};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
constexpr int kMarkerShapes = 7;

using SurfacePtr = CairoSurfacePtr;
using ContextPtr = CairoContextPtr;

// One axis: data range and where it lands in pixels (p0 at lo, p1 at hi).
struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;
  double p0 = 0.0, p1 = 1.0;

  bool drawable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
  double map(double v) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                         : (v - lo) / (hi - lo);
    return p0 + t * (p1 - p0);
  }
};

struct Tick {
  double value = 0.0;
  bool major = true;
  bool labelled = true;
  int exponent = 0;     // log axes: the label is 10^exponent
  bool decade = false;  // log axes: a power of ten
};

// Pixel geometry of one plot; everything scales with the picture.
struct Frame {
  double font = 0.0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // plot area, px (y0 top)
  Axis x, y;
};

// 1, 2 or 5 times a power of ten, close to `raw`.
double nice_step(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double nice = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

constexpr int kLinearTicks = 6;  // aimed-at number of intervals on a linear axis

// The axis range from the data (or the fixed limits).
void fit_range(Axis& axis, double fixed_lo, double fixed_hi, const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!axis.drawable(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) {  // no drawable data
    lo = axis.log ? 1.0 : 0.0;
    hi = axis.log ? 10.0 : 1.0;
  }
  if (axis.log) {
    // Whole decades (markers on the frame are drawn whole: see draw_series).
    double llo = std::floor(std::log10(lo) + 1e-9), lhi = std::ceil(std::log10(hi) - 1e-9);
    if (lhi <= llo) lhi = llo + 1.0;
    lo = std::pow(10.0, llo);
    hi = std::pow(10.0, lhi);
  } else {
    if (hi == lo) {
      const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
      lo -= pad;
      hi += pad;
    }
    const double step = nice_step((hi - lo) / kLinearTicks);
    lo = std::floor(lo / step + 1e-9) * step;
    hi = std::ceil(hi / step - 1e-9) * step;
  }
  if (std::isfinite(fixed_lo) && axis.drawable(fixed_lo)) lo = fixed_lo;
  if (std::isfinite(fixed_hi) && axis.drawable(fixed_hi)) hi = fixed_hi;
  if (!(hi > lo)) {
    throw std::invalid_argument(fmt::format("plot: empty axis range [{}, {}]", lo, hi));
  }
  axis.lo = lo;
  axis.hi = hi;
}

// Ticks of an axis whose labels are `spacing_px` apart at least.
std::vector<Tick> ticks_for(const Axis& axis, double min_label_px) {
  std::vector<Tick> ticks;
  const double length = std::abs(axis.p1 - axis.p0);
  if (axis.log) {
    const int first = static_cast<int>(std::floor(std::log10(axis.lo) + 1e-9));
    const int last = static_cast<int>(std::ceil(std::log10(axis.hi) - 1e-9));
    const double decades = std::log10(axis.hi) - std::log10(axis.lo);
    const double px_per_decade = length / decades;
    // Label every k-th decade so that labels do not collide; on short ranges (up to two and a
    // half decades) label the 2 and 5 ticks as well.
    int every = 1;
    while (every * px_per_decade < min_label_px && every < 100) ++every;
    const bool label_minor = decades <= 2.5;
    const bool show_minor = px_per_decade > 0.6 * min_label_px;
    for (int e = first; e <= last; ++e) {
      for (int m : {1, 2, 5}) {
        const double v = m * std::pow(10.0, e);
        if (v < axis.lo * (1 - 1e-9) || v > axis.hi * (1 + 1e-9)) continue;
        Tick t;
        t.value = v;
        t.exponent = e;
        t.decade = m == 1;
        t.major = m == 1;
        if (!t.major && !show_minor) continue;
        t.labelled = t.major ? (e % every == 0) : label_minor;
        ticks.push_back(t);
      }
    }
  } else {
    double step = nice_step((axis.hi - axis.lo) / kLinearTicks);
    while (step / (axis.hi - axis.lo) * length < min_label_px) step = nice_step(step * 2.01);
    const long first = static_cast<long>(std::ceil(axis.lo / step - 1e-9));
    const long last = static_cast<long>(std::floor(axis.hi / step + 1e-9));
    for (long k = first; k <= last; ++k) {
      Tick t;
      t.value = k == 0 ? 0.0 : k * step;
      ticks.push_back(t);
    }
  }
  return ticks;
}

void set_rgb(cairo_t* cr, const Eigen::Vector3d& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

// Text with its baseline at y; align 0 left, 0.5 centre, 1 right.
void show_text(cairo_t* cr, double x, double y, const std::string& text, double align) {
  cairo_move_to(cr, x - align * text_width(cr, text), y);
  cairo_show_text(cr, text.c_str());
}

// A tick label: "10" with a raised exponent on log decades, the number otherwise.
// Returns its width; draws only when `draw`.
double tick_label(cairo_t* cr, const Tick& t, bool log, double font, double x, double y,
                  double align, bool draw) {
  if (log && t.decade) {
    const std::string base = "10", exp = fmt::format("{}", t.exponent);
    cairo_set_font_size(cr, font);
    const double wb = text_width(cr, base);
    cairo_set_font_size(cr, 0.7 * font);
    const double we = text_width(cr, exp);
    const double w = wb + we;
    if (draw) {
      const double left = x - align * w;
      cairo_set_font_size(cr, font);
      show_text(cr, left, y, base, 0.0);
      cairo_set_font_size(cr, 0.7 * font);
      show_text(cr, left + wb, y - 0.45 * font, exp, 0.0);
      cairo_set_font_size(cr, font);
    }
    cairo_set_font_size(cr, font);
    return w;
  }
  const std::string text = fmt::format("{:g}", t.value);
  cairo_set_font_size(cr, font);
  if (draw) show_text(cr, x, y, text, align);
  return text_width(cr, text);
}

std::vector<double> all_values(const PlotSpec& spec, bool x) {
  std::vector<double> v;
  for (const PlotSeries& s : spec.series) {
    const std::vector<double>& src = x ? s.x : s.y;
    const std::size_t n = std::min(s.x.size(), s.y.size());
    v.insert(v.end(), src.begin(), src.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return v;
}

void check_spec(const PlotSpec& spec) {
  constexpr int kMaxSide = 1 << 14;
  if (spec.width < 64 || spec.height < 64 || spec.width > kMaxSide || spec.height > kMaxSide) {
    throw std::invalid_argument(
        fmt::format("plot: picture size {}x{} outside 64..{}", spec.width, spec.height, kMaxSide));
  }
}

Frame frame_for(const PlotSpec& spec) {
  check_spec(spec);
  Frame f;
  const double w = spec.width, h = spec.height;
  f.font = std::max(10.0, std::min(w, h) / 40.0);
  const double font = f.font;
  f.x0 = 5.2 * font;  // y tick labels and the y label
  f.x1 = w - 1.5 * font;
  f.y0 = (spec.title.empty() ? 1.0 : 2.6) * font;
  f.y1 = h - 3.6 * font;  // x tick labels and the x label
  f.x.log = spec.log_x;
  f.y.log = spec.log_y;
  fit_range(f.x, spec.x_min, spec.x_max, all_values(spec, true));
  fit_range(f.y, spec.y_min, spec.y_max, all_values(spec, false));
  f.x.p0 = f.x0;
  f.x.p1 = f.x1;
  f.y.p0 = f.y1;  // y up
  f.y.p1 = f.y0;
  return f;
}

int colour_of(const PlotSeries& s, std::size_t position) {
  return s.colour >= 0 ? s.colour : static_cast<int>(position);
}
int marker_of(const PlotSeries& s, std::size_t position) {
  return (s.marker >= 0 ? s.marker : static_cast<int>(position)) % kMarkerShapes;
}

// A marker of "radius" r centred at (x, y): filled (or outlined) polygon, or stroked plus / cross.
void draw_marker(cairo_t* cr, int shape, double x, double y, double r, bool hollow) {
  cairo_new_path(cr);
  const double k = std::numbers::sqrt2 / 2.0;
  switch (shape) {
    case 0:
      cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
      break;
    case 1:
      cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r);
      break;
    case 2:
      cairo_move_to(cr, x, y - 1.15 * r);
      cairo_line_to(cr, x + r, y + 0.65 * r);
      cairo_line_to(cr, x - r, y + 0.65 * r);
      cairo_close_path(cr);
      break;
    case 3:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + 0.9 * r, y);
      cairo_line_to(cr, x, y + 1.2 * r);
      cairo_line_to(cr, x - 0.9 * r, y);
      cairo_close_path(cr);
      break;
    case 4:
      cairo_move_to(cr, x, y + 1.15 * r);
      cairo_line_to(cr, x + r, y - 0.65 * r);
      cairo_line_to(cr, x - r, y - 0.65 * r);
      cairo_close_path(cr);
      break;
    case 5:
      cairo_move_to(cr, x - 1.1 * r, y);
      cairo_line_to(cr, x + 1.1 * r, y);
      cairo_move_to(cr, x, y - 1.1 * r);
      cairo_line_to(cr, x, y + 1.1 * r);
      break;
    default: {
      const double d = 1.1 * k * r;  // arms as long as the plus's
      cairo_move_to(cr, x - d, y - d);
      cairo_line_to(cr, x + d, y + d);
      cairo_move_to(cr, x - d, y + d);
      cairo_line_to(cr, x + d, y - d);
      break;
    }
  }
  const bool line_only = shape >= 5;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  if (line_only) {
    cairo_set_line_width(cr, std::max(1.5, 0.22 * r));
    cairo_stroke(cr);
  } else if (hollow) {
    cairo_set_line_width(cr, std::max(1.5, 0.25 * r));
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
  cairo_restore(cr);
}

void set_line_style(cairo_t* cr, const PlotSeries& s, double font) {
  cairo_set_line_width(cr, std::max(1.5, 0.14 * font));
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (s.dashed) {
    const double dash[] = {0.6 * font, 0.35 * font};
    cairo_set_dash(cr, dash, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

// Lines are clipped to the plot area, markers to the plot area widened by a marker, so that a
// point on the frame shows whole.
void draw_series(cairo_t* cr, const Frame& f, const PlotSeries& s, std::size_t position) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const double marker_radius = 0.38 * f.font;
  cairo_save(cr);
  cairo_rectangle(cr, f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0);
  cairo_clip(cr);
  set_rgb(cr, plot_colour(colour_of(s, position)));
  const auto drawable = [&](std::size_t i) { return f.x.drawable(s.x[i]) && f.y.drawable(s.y[i]); };
  if (s.style != PlotSeries::kMarkers) {
    set_line_style(cr, s, f.font);
    cairo_new_path(cr);
    bool pen_down = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!drawable(i)) {
        pen_down = false;
        continue;
      }
      const double px = f.x.map(s.x[i]), py = f.y.map(s.y[i]);
      if (pen_down) {
        cairo_line_to(cr, px, py);
      } else {
        cairo_move_to(cr, px, py);
      }
      pen_down = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  cairo_restore(cr);
  if (s.style != PlotSeries::kLine) {
    cairo_save(cr);
    set_rgb(cr, plot_colour(colour_of(s, position)));
    const double m = 1.3 * marker_radius;
    cairo_rectangle(cr, f.x0 - m, f.y0 - m, f.x1 - f.x0 + 2 * m, f.y1 - f.y0 + 2 * m);
    cairo_clip(cr);
    const double tol = 1e-6 * (f.x1 - f.x0);
    const int shape = marker_of(s, position);
    for (std::size_t i = 0; i < n; ++i) {
      if (!drawable(i)) continue;
      const double px = f.x.map(s.x[i]), py = f.y.map(s.y[i]);
      if (px < f.x0 - tol || px > f.x1 + tol || py < f.y0 - tol || py > f.y1 + tol) continue;
      draw_marker(cr, shape, px, py, marker_radius, s.hollow);
    }
    cairo_restore(cr);
  }
}

void draw_axes(cairo_t* cr, const Frame& f, const PlotSpec& spec) {
  const double font = f.font;
  const double label_font = 0.85 * font;
  cairo_set_font_size(cr, label_font);
  const std::vector<Tick> xt = ticks_for(f.x, 4.0 * label_font);
  const std::vector<Tick> yt = ticks_for(f.y, 1.6 * label_font);

  // Grid: major lines darker than minor ones, under the data.
  cairo_set_line_width(cr, 1.0);
  for (int pass = 0; pass < 2; ++pass) {
    const bool major = pass == 1;
    cairo_set_source_rgb(cr, major ? 0.84 : 0.93, major ? 0.84 : 0.93, major ? 0.84 : 0.93);
    for (const Tick& t : xt) {
      if (t.major != major) continue;
      const double px = std::round(f.x.map(t.value)) + 0.5;
      cairo_move_to(cr, px, f.y0);
      cairo_line_to(cr, px, f.y1);
    }
    for (const Tick& t : yt) {
      if (t.major != major) continue;
      const double py = std::round(f.y.map(t.value)) + 0.5;
      cairo_move_to(cr, f.x0, py);
      cairo_line_to(cr, f.x1, py);
    }
    cairo_stroke(cr);
  }

  // Frame and ticks (outward), labels.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(f.x0) + 0.5, std::round(f.y0) + 0.5,
                  std::round(f.x1) - std::round(f.x0), std::round(f.y1) - std::round(f.y0));
  cairo_stroke(cr);
  for (const Tick& t : xt) {
    const double px = std::round(f.x.map(t.value)) + 0.5;
    cairo_move_to(cr, px, f.y1);
    cairo_line_to(cr, px, f.y1 + (t.major ? 0.4 : 0.22) * font);
    cairo_stroke(cr);
    if (t.labelled) {
      tick_label(cr, t, f.x.log, label_font, px, f.y1 + 1.45 * font, 0.5, true);
    }
  }
  for (const Tick& t : yt) {
    const double py = std::round(f.y.map(t.value)) + 0.5;
    cairo_move_to(cr, f.x0, py);
    cairo_line_to(cr, f.x0 - (t.major ? 0.4 : 0.22) * font, py);
    cairo_stroke(cr);
    if (t.labelled) {
      tick_label(cr, t, f.y.log, label_font, f.x0 - 0.55 * font, py + 0.33 * label_font, 1.0, true);
    }
  }

  // Axis labels and title.
  cairo_set_font_size(cr, font);
  if (!spec.x_label.empty()) {
    show_text(cr, 0.5 * (f.x0 + f.x1), spec.height - 0.8 * font, spec.x_label, 0.5);
  }
  if (!spec.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, 1.3 * font, 0.5 * (f.y0 + f.y1));
    cairo_rotate(cr, -0.5 * std::numbers::pi);
    show_text(cr, 0.0, 0.0, spec.y_label, 0.5);
    cairo_restore(cr);
  }
  if (!spec.title.empty()) {
    cairo_set_font_size(cr, 1.1 * font);
    show_text(cr, 0.5 * (f.x0 + f.x1), 1.7 * font, spec.title, 0.5);
    cairo_set_font_size(cr, font);
  }
}

void draw_legend(cairo_t* cr, const Frame& f, const PlotSpec& spec) {
  if (spec.legend == PlotSpec::kNoLegend) return;
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    if (!spec.series[k].label.empty()) shown.push_back(k);
  }
  if (shown.empty()) return;
  const double font = 0.85 * f.font;
  cairo_set_font_size(cr, font);
  double text = 0.0;
  for (std::size_t k : shown) text = std::max(text, text_width(cr, spec.series[k].label));
  const double pad = 0.6 * font, sample = 2.6 * font, row = 1.45 * font;
  const double w = pad + sample + 0.5 * font + text + pad;
  const double h = 2.0 * pad + row * static_cast<double>(shown.size()) - 0.45 * font;
  const double margin = 0.7 * f.font;
  const bool right = spec.legend == PlotSpec::kTopRight || spec.legend == PlotSpec::kBottomRight;
  const bool top = spec.legend == PlotSpec::kTopRight || spec.legend == PlotSpec::kTopLeft;
  const double bx = right ? f.x1 - margin - w : f.x0 + margin;
  const double by = top ? f.y0 + margin : f.y1 - margin - h;
  cairo_rectangle(cr, bx, by, w, h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t r = 0; r < shown.size(); ++r) {
    const PlotSeries& s = spec.series[shown[r]];
    const double cy = by + pad + 0.5 * font + row * static_cast<double>(r);
    const double sx0 = bx + pad, sx1 = sx0 + sample;
    set_rgb(cr, plot_colour(colour_of(s, shown[r])));
    if (s.style != PlotSeries::kMarkers) {
      set_line_style(cr, s, f.font);
      cairo_move_to(cr, sx0, cy);
      cairo_line_to(cr, sx1, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    if (s.style != PlotSeries::kLine) {
      draw_marker(cr, marker_of(s, shown[r]), 0.5 * (sx0 + sx1), cy, 0.38 * f.font, s.hollow);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, font);
    show_text(cr, sx1 + 0.5 * font, cy + 0.35 * font, s.label, 0.0);
  }
}

SurfacePtr render_surface(const PlotSpec& spec) {
  const Frame f = frame_for(spec);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, spec.width, spec.height),
                     &cairo_surface_destroy);
  ContextPtr owner(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  draw_axes(cr, f, spec);
  for (std::size_t k = 0; k < spec.series.size(); ++k) draw_series(cr, f, spec.series[k], k);
  draw_legend(cr, f, spec);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("plot: cairo: ") +
                             cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface.get());
  return surface;
}

}  // namespace

Eigen::Vector3d plot_colour(int index) {
  const int k = ((index % kPaletteSize) + kPaletteSize) % kPaletteSize;
  return {kPalette[k][0], kPalette[k][1], kPalette[k][2]};
}

Eigen::Vector2d plot_to_pixel(const PlotSpec& spec, double x, double y) {
  const Frame f = frame_for(spec);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!f.x.drawable(x) || !f.y.drawable(y)) return {kNaN, kNaN};
  return {f.x.map(x), f.y.map(y)};
}

RgbImage render_plot(const PlotSpec& spec) {
  const SurfacePtr surface = render_surface(spec);
  return rgb_image(surface.get());
}

std::string plot_png_document(const PlotSpec& spec) {
  const SurfacePtr surface = render_surface(spec);
  return encode_png(surface.get(), "plot");
}

void write_plot_png(const std::filesystem::path& path, const PlotSpec& spec) {
  write_file_atomically(path, plot_png_document(spec));
}

}  // namespace meniscus
