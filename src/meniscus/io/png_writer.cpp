#include "meniscus/io/png_writer.hpp"
#include "meniscus/io/cairo_image.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

// Viridis (matplotlib, van der Walt & Smith 2015) sampled at 9 equally spaced points; linear
// interpolation between them stays within a few 1/255 of the full 256-entry table, and keeps
// the map perceptually uniform and readable in grey scale.
constexpr double kViridis[][3] = {
    {0.267004, 0.004874, 0.329415}, {0.282623, 0.140926, 0.457517}, {0.229739, 0.322361, 0.545706},
    {0.172719, 0.448791, 0.557885}, {0.127568, 0.566949, 0.550556}, {0.157851, 0.683765, 0.501686},
    {0.369214, 0.788888, 0.382914}, {0.678489, 0.863742, 0.189503}, {0.993248, 0.906157, 0.143936},
};
constexpr int kViridisPoints = sizeof(kViridis) / sizeof(kViridis[0]);

// Particles are drawn in this many colour classes, one Cairo fill each: far fewer state changes
// than one fill per particle, and 256 levels are as many as an 8-bit PNG can show.
constexpr int kColourClasses = 256;

// A contrasting ring for free-surface particles: red is absent from viridis.
constexpr double kSurfaceRing[3] = {0.80, 0.0, 0.10};

using SurfacePtr = CairoSurfacePtr;
using ContextPtr = CairoContextPtr;

// Pixel geometry of one frame; everything scales with the picture so small previews stay legible.
struct Layout {
  double font = 0.0;                                          // px
  double plot_x0 = 0, plot_y0 = 0, plot_x1 = 0, plot_y1 = 0;  // plot area, px
  double bar_x0 = 0, bar_width = 0, bar_y0 = 0, bar_y1 = 0;   // colour bar, px
  double scale = 0.0;                                         // px per m
  Eigen::Vector2d view_centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d plot_centre = Eigen::Vector2d::Zero();
};

void check_style(const PngStyle& style) {
  constexpr int kMaxSide = 1 << 14;
  if (style.width < 16 || style.height < 16 || style.width > kMaxSide || style.height > kMaxSide) {
    throw std::invalid_argument(
        fmt::format("png: picture size {}x{} outside 16..{}", style.width, style.height, kMaxSide));
  }
  if (!(style.view_max.x() > style.view_min.x()) || !(style.view_max.y() > style.view_min.y())) {
    throw std::invalid_argument("png: empty view (view_max must exceed view_min)");
  }
}

Layout layout_for(const PngStyle& style) {
  Layout l;
  const double w = style.width, h = style.height;
  l.font = std::max(9.0, std::min(w, h) / 40.0);
  const double f = l.font;
  l.plot_x0 = f;
  l.plot_x1 = w - 5.5 * f;  // colour bar and its labels on the right
  l.plot_y0 = 2.5 * f;      // title above
  l.plot_y1 = h - 2.5 * f;  // time and scale bar below
  l.bar_width = 1.1 * f;
  l.bar_x0 = l.plot_x1 + 0.8 * f;
  l.bar_y0 = l.plot_y0 + 1.8 * f;  // room for the bar's label
  l.bar_y1 = l.plot_y1;
  const Eigen::Vector2d extent = style.view_max - style.view_min;
  l.scale = std::min((l.plot_x1 - l.plot_x0) / extent.x(), (l.plot_y1 - l.plot_y0) / extent.y());
  l.view_centre = 0.5 * (style.view_min + style.view_max);
  l.plot_centre = {0.5 * (l.plot_x0 + l.plot_x1), 0.5 * (l.plot_y0 + l.plot_y1)};
  return l;
}

Eigen::Vector2d to_pixel(const Layout& l, const Eigen::Vector2d& world) {
  // y up in the world, down in the picture.
  return {l.plot_centre.x() + l.scale * (world.x() - l.view_centre.x()),
          l.plot_centre.y() - l.scale * (world.y() - l.view_centre.y())};
}

// 1, 2 or 5 times a power of ten, close to `raw` (round: nearest; otherwise not above).
double nice_number(double raw, bool round) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  double nice;
  if (round) {
    nice = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  } else {
    nice = norm >= 5.0 ? 5.0 : norm >= 2.0 ? 2.0 : 1.0;
  }
  return nice * magnitude;
}

double effective_speed_max(const PngStyle& style) {
  return style.speed_max > 0.0 && std::isfinite(style.speed_max) ? style.speed_max : 1.0;
}

void set_rgb(cairo_t* cr, const Eigen::Vector3d& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

void show_text(cairo_t* cr, double x, double y, const std::string& text, double align) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, x - align * ext.x_advance, y);
  cairo_show_text(cr, text.c_str());
}

template <int Dim>
void draw_particles(cairo_t* cr, const Layout& l, const ParticleStore<Dim>& store,
                    const PngStyle& style) {
  const double diameter = style.particle_diameter > 0.0 ? style.particle_diameter : style.spacing;
  const double radius = diameter > 0.0 ? std::max(0.75, 0.5 * diameter * l.scale) : 2.0;
  // A slice one spacing thick holds one layer of the initial lattice.
  const double half_slice = 0.5 * (style.spacing > 0.0 ? style.spacing : diameter);
  const double inv_speed = 1.0 / effective_speed_max(style);

  std::vector<std::vector<std::size_t>> classes(kColourClasses);
  std::vector<std::size_t> surface;
  for (std::size_t i = 0; i < store.owned; ++i) {
    if constexpr (Dim == 3) {
      if (half_slice > 0.0 && std::abs(store.position[i].z() - style.slice_z) > half_slice) {
        continue;
      }
    }
    const double t = std::clamp(store.velocity[i].norm() * inv_speed, 0.0, 1.0);
    classes[static_cast<int>(t * (kColourClasses - 1) + 0.5)].push_back(i);
    if (store.surface[i] != 0) surface.push_back(i);
  }

  auto add_circle = [&](std::size_t i, double r) {
    const Eigen::Vector2d p =
        to_pixel(l, Eigen::Vector2d(store.position[i].x(), store.position[i].y()));
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x(), p.y(), r, 0.0, 2.0 * std::numbers::pi);
  };
  for (int k = 0; k < kColourClasses; ++k) {
    if (classes[k].empty()) continue;
    set_rgb(cr, viridis(static_cast<double>(k) / (kColourClasses - 1)));
    for (std::size_t i : classes[k]) add_circle(i, radius);
    cairo_fill(cr);
  }
  if (!surface.empty()) {
    const double ring = std::max(1.0, 0.3 * radius);
    cairo_set_source_rgb(cr, kSurfaceRing[0], kSurfaceRing[1], kSurfaceRing[2]);
    cairo_set_line_width(cr, ring);
    for (std::size_t i : surface) add_circle(i, std::max(0.5, radius - 0.5 * ring));
    cairo_stroke(cr);
  }
}

void draw_colour_bar(cairo_t* cr, const Layout& l, const PngStyle& style) {
  const double speed_max = effective_speed_max(style);
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, l.bar_y1, 0.0, l.bar_y0);
  for (int k = 0; k < kViridisPoints; ++k) {
    cairo_pattern_add_color_stop_rgb(gradient, static_cast<double>(k) / (kViridisPoints - 1),
                                     kViridis[k][0], kViridis[k][1], kViridis[k][2]);
  }
  cairo_rectangle(cr, l.bar_x0, l.bar_y0, l.bar_width, l.bar_y1 - l.bar_y0);
  cairo_set_source(cr, gradient);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(gradient);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);

  cairo_set_font_size(cr, 0.8 * l.font);
  show_text(cr, l.bar_x0, l.bar_y0 - 0.6 * l.font, "|v| (m/s)", 0.0);
  const double step = nice_number(speed_max / 5.0, true);
  for (int k = 0; k * step <= speed_max * (1.0 + 1e-9); ++k) {
    const double y = l.bar_y1 - (k * step / speed_max) * (l.bar_y1 - l.bar_y0);
    const double x1 = l.bar_x0 + l.bar_width;
    cairo_move_to(cr, x1, y);
    cairo_line_to(cr, x1 + 0.3 * l.font, y);
    cairo_stroke(cr);
    show_text(cr, x1 + 0.45 * l.font, y + 0.3 * l.font, fmt::format("{:g}", k * step), 0.0);
  }
}

void draw_scale_bar(cairo_t* cr, const Layout& l, const PngStyle& style) {
  const double view_width = style.view_max.x() - style.view_min.x();
  const double length = nice_number(view_width / 5.0, false);  // m
  const double px = length * l.scale;
  const double x1 = l.plot_x1 - 0.5 * l.font;
  const double y = style.height - 1.0 * l.font;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, x1 - px, y - 0.15 * l.font, px, 0.3 * l.font);
  cairo_fill(cr);
  cairo_set_font_size(cr, 0.8 * l.font);
  show_text(cr, x1 - 0.5 * px, y - 0.5 * l.font, fmt::format("{:g} mm", length * 1e3), 0.5);
}

template <int Dim>
void draw_frame(cairo_t* cr, const ParticleStore<Dim>& store, const PngStyle& style) {
  const Layout l = layout_for(style);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  cairo_save(cr);
  cairo_rectangle(cr, l.plot_x0, l.plot_y0, l.plot_x1 - l.plot_x0, l.plot_y1 - l.plot_y0);
  cairo_clip(cr);
  draw_particles(cr, l, store, style);
  cairo_restore(cr);

  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, l.plot_x0 + 0.5, l.plot_y0 + 0.5, l.plot_x1 - l.plot_x0 - 1.0,
                  l.plot_y1 - l.plot_y0 - 1.0);
  cairo_stroke(cr);

  draw_colour_bar(cr, l, style);
  draw_scale_bar(cr, l, style);

  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, l.font);
  if (!style.title.empty()) show_text(cr, l.plot_x0, 1.6 * l.font, style.title, 0.0);
  std::string label = fmt::format("t = {:.3f} ms", style.time * 1e3);
  if constexpr (Dim == 3) label += fmt::format(", slice z = {:.3f} mm", style.slice_z * 1e3);
  show_text(cr, l.plot_x0, style.height - 0.8 * l.font, label, 0.0);
}

template <int Dim>
SurfacePtr render_surface(const ParticleStore<Dim>& store, const PngStyle& style) {
  check_style(style);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, style.width, style.height),
                     &cairo_surface_destroy);
  ContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
  draw_frame(cr.get(), store, style);
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("png: cairo: ") +
                             cairo_status_to_string(cairo_status(cr.get())));
  }
  cairo_surface_flush(surface.get());
  return surface;
}

}  // namespace

Eigen::Vector3d viridis(double t) {
  const double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (kViridisPoints - 1);
  const int k = std::min(static_cast<int>(x), kViridisPoints - 2);
  const double u = x - k;
  Eigen::Vector3d c;
  for (int j = 0; j < 3; ++j) c[j] = (1.0 - u) * kViridis[k][j] + u * kViridis[k + 1][j];
  return c;
}

Eigen::Vector2d world_to_pixel(const PngStyle& style, const Eigen::Vector2d& world) {
  check_style(style);
  return to_pixel(layout_for(style), world);
}

template <int Dim>
RgbImage render_image(const ParticleStore<Dim>& store, const PngStyle& style) {
  const SurfacePtr surface = render_surface(store, style);
  return rgb_image(surface.get());
}

template <int Dim>
std::string png_document(const ParticleStore<Dim>& store, const PngStyle& style) {
  const SurfacePtr surface = render_surface(store, style);
  return encode_png(surface.get(), "png");
}

template <int Dim>
void write_png(const std::filesystem::path& path, const ParticleStore<Dim>& store,
               const PngStyle& style) {
  write_file_atomically(path, png_document(store, style));
}

template <int Dim>
PngStyle png_style_for(const ParticleStore<Dim>& store, double spacing, double margin_fraction) {
  PngStyle style;
  style.spacing = spacing;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec<Dim> lo = Vec<Dim>::Constant(kInf), hi = Vec<Dim>::Constant(-kInf);
  double speed_max = 0.0;
  for (std::size_t i = 0; i < store.owned; ++i) {
    lo = lo.cwiseMin(store.position[i]);
    hi = hi.cwiseMax(store.position[i]);
    speed_max = std::max(speed_max, store.velocity[i].norm());
  }
  if (store.owned == 0) {
    lo.setZero();
    hi.setZero();
  }
  const Eigen::Vector2d centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  // Discs reach half a spacing beyond the outermost centres.
  double side = std::max(hi.x() - lo.x(), hi.y() - lo.y()) + spacing;
  if (!(side > 0.0)) side = 1e-3;  // one particle, no spacing: a 1 mm view
  side *= 1.0 + 2.0 * std::max(0.0, margin_fraction);
  style.view_min = centre - Eigen::Vector2d::Constant(0.5 * side);
  style.view_max = centre + Eigen::Vector2d::Constant(0.5 * side);
  style.speed_max = speed_max;
  if constexpr (Dim == 3) style.slice_z = 0.5 * (lo.z() + hi.z());
  return style;
}

template RgbImage render_image<2>(const ParticleStore<2>&, const PngStyle&);
template RgbImage render_image<3>(const ParticleStore<3>&, const PngStyle&);
template std::string png_document<2>(const ParticleStore<2>&, const PngStyle&);
template std::string png_document<3>(const ParticleStore<3>&, const PngStyle&);
template void write_png<2>(const std::filesystem::path&, const ParticleStore<2>&, const PngStyle&);
template void write_png<3>(const std::filesystem::path&, const ParticleStore<3>&, const PngStyle&);
template PngStyle png_style_for<2>(const ParticleStore<2>&, double, double);
template PngStyle png_style_for<3>(const ParticleStore<3>&, double, double);

}  // namespace meniscus
