#pragma once
// Plumbing shared by the Cairo pictures (png_writer, plot): owning handles, the encoded PNG
// and an RGB copy of an image surface. Private to the library (includes cairo.h).
#include <cairo.h>

#include <memory>
#include <string>
#include <string_view>

#include "meniscus/io/png_writer.hpp"

namespace meniscus {

using CairoSurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using CairoContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

// The surface encoded as a PNG file; `what` names the caller in the error if encoding fails.
std::string encode_png(cairo_surface_t* surface, std::string_view what);

// An RGB24 image surface as 8-bit RGB rows, top to bottom.
RgbImage rgb_image(cairo_surface_t* surface);

}  // namespace meniscus
