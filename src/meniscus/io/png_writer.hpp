#pragma once
// Quick-look frames (.png) drawn with Cairo: particles as discs coloured by speed (viridis),
// a colour bar in m/s, free-surface particles ringed in red, the time, a title and a scale bar.
// The view is fixed by the caller so that the frames of a run line up as a movie. In 3D the
// picture is a slice |z - slice_z| <= spacing/2 seen along z.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "meniscus/core/eigen.hpp"
#include "meniscus/core/particles.hpp"

namespace meniscus {

struct PngStyle {
  Eigen::Vector2d view_min = Eigen::Vector2d::Zero();  // world (x, y) of the view, m
  Eigen::Vector2d view_max = Eigen::Vector2d::Ones();
  double speed_max = 1.0;  // top of the colour bar, m/s (<= 0: 1 m/s)
  double time = 0.0;       // simulated seconds, shown as "t = ... ms"
  std::string title;
  int width = 800;  // pixels
  int height = 800;
  double particle_diameter = 0.0;  // m; 0: the spacing
  double spacing = 0.0;            // initial particle spacing, m
  double slice_z = 0.0;            // 3D only: centre of the drawn slice, m
};

// A rendered frame, 8-bit RGB, rows top to bottom.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const std::size_t at = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[at], rgb[at + 1], rgb[at + 2]};
  }
};

// Where a world point (x, y) lands in the picture, in pixels from the top-left corner.
Eigen::Vector2d world_to_pixel(const PngStyle& style, const Eigen::Vector2d& world);

// The colour map, t in [0, 1] clamped: RGB in [0, 1].
Eigen::Vector3d viridis(double t);

template <int Dim>
RgbImage render_image(const ParticleStore<Dim>& store, const PngStyle& style);

// The encoded PNG file.
template <int Dim>
std::string png_document(const ParticleStore<Dim>& store, const PngStyle& style);

// png_document written atomically; IoError on failure.
template <int Dim>
void write_png(const std::filesystem::path& path, const ParticleStore<Dim>& store,
               const PngStyle& style);

// A square view around the owned particles' (x, y) bounding box, widened by the disc size and by
// `margin_fraction` of its side on every edge; speed_max is the current maximum speed (callers
// wanting a steady colour scale fix it from the early frames); slice_z is the middle of the z
// range in 3D.
template <int Dim>
PngStyle png_style_for(const ParticleStore<Dim>& store, double spacing, double margin_fraction);

}  // namespace meniscus
