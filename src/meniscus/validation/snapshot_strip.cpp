#include "meniscus/validation/snapshot_strip.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/cairo_image.hpp"

namespace meniscus {
namespace {

constexpr int kMaxWidth = 32767;

std::vector<std::string> caption_lines(const std::string& caption) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= caption.size()) {
    const std::size_t end = caption.find('\n', start);
    lines.push_back(
        caption.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

void centred_text(cairo_t* cr, double centre_x, double baseline, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_move_to(cr, centre_x - 0.5 * ext.x_advance, baseline);
  cairo_show_text(cr, text.c_str());
}

CairoSurfacePtr render(const std::vector<StripPanel>& panels, const StripOptions& o,
                       std::vector<StripRect>& rects) {
  if (panels.empty()) throw std::invalid_argument("snapshot strip: no panels");
  if (o.panel_height < 8 || o.panel_height > 4096) {
    throw std::invalid_argument("snapshot strip: panel height " + std::to_string(o.panel_height) +
                                " outside 8..4096");
  }
  std::vector<CairoSurfacePtr> pictures;
  for (const StripPanel& p : panels) {
    CairoSurfacePtr s(cairo_image_surface_create_from_png(p.png.c_str()), &cairo_surface_destroy);
    const cairo_status_t status = cairo_surface_status(s.get());
    if (status != CAIRO_STATUS_SUCCESS) {
      throw IoError(
          p.png,
          status == CAIRO_STATUS_FILE_NOT_FOUND ? "no such file" : cairo_status_to_string(status),
          "read");
    }
    if (cairo_image_surface_get_width(s.get()) <= 0 ||
        cairo_image_surface_get_height(s.get()) <= 0) {
      throw IoError(p.png, "empty picture", "read");
    }
    pictures.push_back(std::move(s));
  }
  const int margin = std::max(0, o.margin), gap = std::max(0, o.gap);
  const int top = margin + (o.title.empty() ? 0 : std::max(0, o.title_height));
  // Caption widths, measured on a scratch surface with the font the captions use.
  CairoSurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1),
                          &cairo_surface_destroy);
  CairoContextPtr measure(cairo_create(scratch.get()), &cairo_destroy);
  cairo_select_font_face(measure.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(measure.get(), o.font_size);
  rects.clear();
  long x = margin;
  for (std::size_t k = 0; k < pictures.size(); ++k) {
    const double w = cairo_image_surface_get_width(pictures[k].get());
    const double h = cairo_image_surface_get_height(pictures[k].get());
    const int width = std::max(1, static_cast<int>(std::lround(w * o.panel_height / h)));
    double caption = 0.0;
    for (const std::string& line : caption_lines(panels[k].caption)) {
      cairo_text_extents_t ext;
      cairo_text_extents(measure.get(), line.c_str(), &ext);
      caption = std::max(caption, ext.x_advance);
    }
    // The slot is as wide as the picture or its caption; the picture centred in it.
    const int slot = std::max(width, static_cast<int>(std::ceil(caption)) + 4);
    if (k > 0) x += gap;
    rects.push_back({static_cast<int>(std::min<long>(x + (slot - width) / 2, kMaxWidth)), top,
                     width, o.panel_height});
    x += slot;
    if (x + margin > kMaxWidth) {
      throw std::invalid_argument("snapshot strip: wider than " + std::to_string(kMaxWidth) +
                                  " pixels");
    }
  }
  const int total_width = static_cast<int>(x + margin);
  const int total_height = top + o.panel_height + std::max(0, o.caption_height) + margin;

  CairoSurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, total_width, total_height),
                          &cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("snapshot strip: ") +
                             cairo_status_to_string(cairo_surface_status(surface.get())));
  }
  CairoContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  for (std::size_t k = 0; k < pictures.size(); ++k) {
    const StripRect& r = rects[k];
    cairo_save(cr.get());
    cairo_rectangle(cr.get(), r.x, r.y, r.width, r.height);
    cairo_clip(cr.get());
    cairo_translate(cr.get(), r.x, r.y);
    cairo_scale(cr.get(),
                r.width / static_cast<double>(cairo_image_surface_get_width(pictures[k].get())),
                r.height / static_cast<double>(cairo_image_surface_get_height(pictures[k].get())));
    cairo_set_source_surface(cr.get(), pictures[k].get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_GOOD);
    cairo_pattern_set_extend(cairo_get_source(cr.get()), CAIRO_EXTEND_PAD);
    cairo_paint(cr.get());
    cairo_restore(cr.get());
  }
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr.get(), 0, 0, 0);
  cairo_set_font_size(cr.get(), o.font_size);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const StripRect& r = rects[k];
    double baseline = r.y + r.height + 1.2 * o.font_size;
    for (const std::string& line : caption_lines(panels[k].caption)) {
      centred_text(cr.get(), r.x + 0.5 * r.width, baseline, line);
      baseline += 1.25 * o.font_size;
    }
  }
  if (!o.title.empty()) {
    cairo_set_font_size(cr.get(), 1.15 * o.font_size);
    cairo_move_to(cr.get(), margin, margin + 0.5 * o.title_height + 0.4 * o.font_size);
    cairo_show_text(cr.get(), o.title.c_str());
  }
  cairo_surface_flush(surface.get());
  return surface;
}

}  // namespace

Strip compose_strip(const std::vector<StripPanel>& panels, const StripOptions& options) {
  Strip strip;
  const CairoSurfacePtr surface = render(panels, options, strip.panels);
  strip.image = rgb_image(surface.get());
  return strip;
}

std::string strip_png_document(const std::vector<StripPanel>& panels, const StripOptions& options) {
  std::vector<StripRect> rects;
  const CairoSurfacePtr surface = render(panels, options, rects);
  return encode_png(surface.get(), "snapshot strip");
}

void write_strip_png(const std::filesystem::path& path, const std::vector<StripPanel>& panels,
                     const StripOptions& options) {
  write_file_atomically(path, strip_png_document(panels, options));
}

}  // namespace meniscus
