// Quick-look PNG frames: file format, picture size, and that particles land where the view
// says they should, in 2D and in a 3D slice.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>

#include "io_test_support.hpp"
#include "meniscus/io/atomic_file.hpp"
#include "meniscus/io/png_writer.hpp"

namespace meniscus {
namespace {

using Rgb = std::array<std::uint8_t, 3>;
constexpr Rgb kWhite = {255, 255, 255};

std::uint32_t big_endian_u32(const std::string& bytes, std::size_t at) {
  return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
         (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) |
         std::uint32_t(std::uint8_t(bytes[at + 3]));
}

// Checks the signature and the IHDR chunk, which the PNG standard requires first.
void expect_png_of_size(const std::string& bytes, int width, int height) {
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(big_endian_u32(bytes, 8), 13u);  // IHDR length
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(big_endian_u32(bytes, 16), static_cast<std::uint32_t>(width));
  EXPECT_EQ(big_endian_u32(bytes, 20), static_cast<std::uint32_t>(height));
}

Rgb pixel_at(const RgbImage& image, const PngStyle& style, double x, double y) {
  const Eigen::Vector2d p = world_to_pixel(style, Eigen::Vector2d(x, y));
  return image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

Rgb to_bytes(const Eigen::Vector3d& c) {
  return {static_cast<std::uint8_t>(c[0] * 255 + 0.5), static_cast<std::uint8_t>(c[1] * 255 + 0.5),
          static_cast<std::uint8_t>(c[2] * 255 + 0.5)};
}

void expect_close(const Rgb& got, const Rgb& want, int tolerance) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(got[k], want[k], tolerance) << "channel " << k;
  }
}

// Three particles far apart: still, fast, and still on the free surface.
template <int Dim>
ParticleStore<Dim> three_particles(double z_of_second = 0.0) {
  ParticleStore<Dim> s;
  auto at = [](double x, double y, double z) {
    Vec<Dim> v = Vec<Dim>::Zero();
    v[0] = x;
    v[1] = y;
    if constexpr (Dim == 3) v[2] = z;
    return v;
  };
  Vec<Dim> fast = Vec<Dim>::Zero();
  fast[0] = 2.0;  // m/s, at the top of the colour bar
  s.add(at(-2e-3, -2e-3, 0.0), Vec<Dim>::Zero(), 1e-6, 1000.0, 0);
  s.add(at(2e-3, 2e-3, z_of_second), fast, 1e-6, 1000.0, 0);
  s.add(at(2e-3, -2e-3, 0.0), Vec<Dim>::Zero(), 1e-6, 1000.0, 0);
  s.surface[2] = 1;
  return s;
}

PngStyle test_style() {
  PngStyle style;
  style.view_min = Eigen::Vector2d(-4e-3, -4e-3);
  style.view_max = Eigen::Vector2d(4e-3, 4e-3);
  style.speed_max = 2.0;
  style.time = 1.234e-3;
  style.title = "test frame";
  style.spacing = 0.5e-3;  // discs of about 25 px
  return style;
}

TEST(PngWriter, ViridisEndsAndMiddle) {
  expect_close(to_bytes(viridis(0.0)), {68, 1, 84}, 1);
  expect_close(to_bytes(viridis(1.0)), {253, 231, 37}, 1);
  expect_close(to_bytes(viridis(0.5)), {33, 145, 140}, 1);
  expect_close(to_bytes(viridis(-3.0)), to_bytes(viridis(0.0)), 0);  // clamped
  expect_close(to_bytes(viridis(7.0)), to_bytes(viridis(1.0)), 0);
}

TEST(PngWriter, FileHasSignatureAndRequestedSize2D) {
  io_test::TempDir dir;
  PngStyle style = test_style();
  style.width = 640;
  style.height = 480;
  write_png(dir / "frame.png", three_particles<2>(), style);
  expect_png_of_size(io_test::read_all(dir / "frame.png"), 640, 480);
  EXPECT_FALSE(std::filesystem::exists(dir / "frame.png.tmp"));
}

TEST(PngWriter, FileHasSignatureAndRequestedSize3D) {
  io_test::TempDir dir;
  PngStyle style = test_style();
  style.width = 300;
  style.height = 500;
  write_png(dir / "frame.png", three_particles<3>(), style);
  expect_png_of_size(io_test::read_all(dir / "frame.png"), 300, 500);
}

TEST(PngWriter, DocumentMatchesFile) {
  io_test::TempDir dir;
  const auto store = three_particles<2>();
  write_png(dir / "a.png", store, test_style());
  EXPECT_EQ(io_test::read_all(dir / "a.png"), png_document(store, test_style()));
}

TEST(PngWriter, ParticlesAreDrawnWhereTheViewPutsThem2D) {
  const PngStyle style = test_style();
  const RgbImage image = render_image(three_particles<2>(), style);
  ASSERT_EQ(image.width, 800);
  ASSERT_EQ(image.height, 800);
  // Disc centres carry the colour map: still = bottom of viridis, 2 m/s = top.
  expect_close(pixel_at(image, style, -2e-3, -2e-3), to_bytes(viridis(0.0)), 3);
  expect_close(pixel_at(image, style, 2e-3, 2e-3), to_bytes(viridis(1.0)), 3);
  // Background between particles stays white.
  EXPECT_EQ(pixel_at(image, style, 0.0, 0.0), kWhite);
  EXPECT_EQ(pixel_at(image, style, -2e-3, 2e-3), kWhite);
}

TEST(PngWriter, SurfaceParticlesAreRinged) {
  const PngStyle style = test_style();
  const RgbImage image = render_image(three_particles<2>(), style);
  // Near the disc edge of the surface particle: red ring, not viridis purple.
  const Eigen::Vector2d centre = world_to_pixel(style, Eigen::Vector2d(2e-3, -2e-3));
  const Eigen::Vector2d edge = world_to_pixel(style, Eigen::Vector2d(2e-3 + 0.22e-3, -2e-3));
  const Rgb ring = image.pixel(static_cast<int>(edge.x()), static_cast<int>(centre.y()));
  EXPECT_GT(ring[0], 150) << int(ring[0]) << "," << int(ring[1]) << "," << int(ring[2]);
  EXPECT_LT(ring[1], 60);
  // Its centre keeps the speed colour.
  expect_close(pixel_at(image, style, 2e-3, -2e-3), to_bytes(viridis(0.0)), 3);
  // The non-surface particle has no ring at the same offset.
  const Eigen::Vector2d other = world_to_pixel(style, Eigen::Vector2d(-2e-3 + 0.22e-3, -2e-3));
  const Rgb plain = image.pixel(static_cast<int>(other.x()), static_cast<int>(other.y()));
  expect_close(plain, to_bytes(viridis(0.0)), 3);
}

TEST(PngWriter, SliceShowsOnlyParticlesNearSliceZ3D) {
  PngStyle style = test_style();
  style.slice_z = 0.0;
  // The fast particle sits one spacing off the slice: it must not be drawn.
  const RgbImage off = render_image(three_particles<3>(0.5e-3), style);
  EXPECT_NE(pixel_at(off, style, -2e-3, -2e-3), kWhite);
  EXPECT_EQ(pixel_at(off, style, 2e-3, 2e-3), kWhite);
  // Within half a spacing it is.
  const RgbImage on = render_image(three_particles<3>(0.2e-3), style);
  expect_close(pixel_at(on, style, 2e-3, 2e-3), to_bytes(viridis(1.0)), 3);
  // Moving the slice to the particle shows it alone.
  style.slice_z = 0.5e-3;
  const RgbImage moved = render_image(three_particles<3>(0.5e-3), style);
  EXPECT_NE(pixel_at(moved, style, 2e-3, 2e-3), kWhite);
  EXPECT_EQ(pixel_at(moved, style, -2e-3, -2e-3), kWhite);
}

TEST(PngWriter, GhostsAreNotDrawn) {
  auto store = three_particles<2>();
  store.resize(4);  // one ghost at the origin
  store.position[3] = Vec<2>::Zero();
  const PngStyle style = test_style();
  EXPECT_EQ(pixel_at(render_image(store, style), style, 0.0, 0.0), kWhite);
}

TEST(PngWriter, StyleForFitsTheParticles) {
  const auto store = io_test::random_store<3>(200, 0);  // positions in (-1, 1) mm
  const PngStyle style = png_style_for(store, 0.1e-3, 0.1);
  const Eigen::Vector2d side = style.view_max - style.view_min;
  EXPECT_DOUBLE_EQ(side.x(), side.y());  // square
  double speed = 0.0, z_lo = 1.0, z_hi = -1.0;
  for (std::size_t i = 0; i < store.owned; ++i) {
    const auto& x = store.position[i];
    EXPECT_GT(x.x(), style.view_min.x());
    EXPECT_LT(x.x(), style.view_max.x());
    EXPECT_GT(x.y(), style.view_min.y());
    EXPECT_LT(x.y(), style.view_max.y());
    speed = std::max(speed, store.velocity[i].norm());
    z_lo = std::min(z_lo, x.z());
    z_hi = std::max(z_hi, x.z());
  }
  EXPECT_EQ(style.speed_max, speed);
  EXPECT_DOUBLE_EQ(style.slice_z, 0.5 * (z_lo + z_hi));
  EXPECT_EQ(style.spacing, 0.1e-3);
  EXPECT_GT(side.x(), 2e-3 * 0.99);
  EXPECT_LT(side.x(), 2e-3 * 1.5);
}

TEST(PngWriter, StyleForEmptyOrSingleParticleIsStillDrawable) {
  ParticleStore<2> one;
  one.add(Vec<2>(1e-3, 1e-3), Vec<2>::Zero(), 1.0, 1.0, 0);
  for (const auto& store : {ParticleStore<2>{}, one}) {
    const PngStyle style = png_style_for(store, 0.0, 0.1);
    EXPECT_GT(style.view_max.x(), style.view_min.x());
    EXPECT_NO_THROW(png_document(store, style));  // speed_max 0 falls back to 1 m/s
  }
}

TEST(PngWriter, BadStyleAndBadPathAreReported) {
  PngStyle style = test_style();
  style.width = 0;
  EXPECT_THROW(render_image(three_particles<2>(), style), std::invalid_argument);
  style = test_style();
  style.view_max = style.view_min;
  EXPECT_THROW(render_image(three_particles<2>(), style), std::invalid_argument);
  io_test::TempDir dir;
  EXPECT_THROW(write_png(dir / "missing" / "f.png", three_particles<2>(), test_style()), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace meniscus
