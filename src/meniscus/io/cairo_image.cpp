#include "meniscus/io/cairo_image.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace meniscus {
namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string encode_png(cairo_surface_t* surface, std::string_view what) {
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, &append_to_string, &bytes);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string(what) + ": encoding failed: " + cairo_status_to_string(status));
  }
  return bytes;
}

RgbImage rgb_image(cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  RgbImage image;
  image.width = cairo_image_surface_get_width(surface);
  image.height = cairo_image_surface_get_height(surface);
  image.rgb.resize(3 * static_cast<std::size_t>(image.width) * image.height);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      // RGB24 pixels are native-endian 32-bit words 0x00RRGGBB.
      std::uint32_t word;
      std::memcpy(&word, data + static_cast<std::size_t>(y) * stride + 4 * x, sizeof(word));
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * image.width + x);
      image.rgb[at] = static_cast<std::uint8_t>(word >> 16);
      image.rgb[at + 1] = static_cast<std::uint8_t>(word >> 8);
      image.rgb[at + 2] = static_cast<std::uint8_t>(word);
    }
  }
  return image;
}

}  // namespace meniscus
