// Snapshot strips (validation/snapshot_strip.hpp): two small solid-colour PNGs made here are
// scaled to the common height and placed side by side; the strip's size follows the layout and
// its pixels come from the inputs; an unreadable picture is an IoError naming it.
#include "meniscus/validation/snapshot_strip.hpp"

#include <cairo/cairo.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>

#include "io_test_support.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using io_test::read_all;
using io_test::TempDir;
using Rgb = std::array<std::uint8_t, 3>;

void write_solid_png(const fs::path& path, int width, int height, double r, double g, double b) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, r, g, b);
  cairo_paint(cr);
  cairo_destroy(cr);
  ASSERT_EQ(cairo_surface_write_to_png(s, path.c_str()), CAIRO_STATUS_SUCCESS);
  cairo_surface_destroy(s);
}

TEST(SnapshotStrip, PanelsScaledToOneHeightSideBySideWithPixelsFromTheInputs) {
  const TempDir dir;
  write_solid_png(dir / "red.png", 40, 20, 1, 0, 0);   // 2:1
  write_solid_png(dir / "blue.png", 30, 30, 0, 0, 1);  // 1:1
  StripOptions o;
  o.panel_height = 60;
  o.gap = 10;
  o.margin = 5;
  o.caption_height = 40;
  o.title = "two panels";
  o.title_height = 20;
  const Strip s = compose_strip(
      {{dir / "red.png", "t = 0.00 ms\npaper: square"}, {dir / "blue.png", "t = 1.00 ms"}}, o);
  ASSERT_EQ(s.panels.size(), 2u);
  EXPECT_EQ(s.panels[0].x, 5);
  EXPECT_EQ(s.panels[0].y, 5 + 20);
  EXPECT_EQ(s.panels[0].width, 120);
  EXPECT_EQ(s.panels[0].height, 60);
  // The second caption is wider than its 60-pixel picture: the slot widens, the picture is
  // centred in it.
  EXPECT_GE(s.panels[1].x, 5 + 120 + 10);
  EXPECT_EQ(s.panels[1].width, 60);
  const int slot = s.image.width - 5 - (5 + 120 + 10);
  EXPECT_GE(slot, 60);
  EXPECT_NEAR(s.panels[1].x - (5 + 120 + 10), (slot - 60) / 2, 1);
  EXPECT_EQ(s.image.height, 5 + 20 + 60 + 40 + 5);
  // Inside each panel, its picture's colour; in the gap and the margin, white.
  const auto inside = [&](const StripRect& r, int dx, int dy) {
    return s.image.pixel(r.x + dx, r.y + dy);
  };
  EXPECT_EQ(inside(s.panels[0], 60, 30), (Rgb{255, 0, 0}));
  EXPECT_EQ(inside(s.panels[0], 1, 1), (Rgb{255, 0, 0}));
  EXPECT_EQ(inside(s.panels[0], 118, 58), (Rgb{255, 0, 0}));
  EXPECT_EQ(inside(s.panels[1], 30, 30), (Rgb{0, 0, 255}));
  EXPECT_EQ(inside(s.panels[1], 58, 1), (Rgb{0, 0, 255}));
  EXPECT_EQ(s.image.pixel(5 + 120 + 5, 25 + 30), (Rgb{255, 255, 255}));  // the gap
  EXPECT_EQ(s.image.pixel(2, 50), (Rgb{255, 255, 255}));                 // the margin
  // The captions put dark pixels under the panels, and only there.
  int dark_under_first = 0, dark_beside = 0;
  for (int y = 25 + 60; y < s.image.height; ++y) {
    for (int x = 0; x < s.image.width; ++x) {
      const Rgb p = s.image.pixel(x, y);
      if (p[0] < 128 && p[1] < 128 && p[2] < 128) {
        if (x >= 5 && x < 125) ++dark_under_first;
        if (x >= 125 && x < 135) ++dark_beside;
      }
    }
  }
  EXPECT_GT(dark_under_first, 20);
  EXPECT_EQ(dark_beside, 0);

  // The file: a PNG of the same size.
  write_strip_png(dir / "strip.png", {{dir / "red.png", "a"}, {dir / "blue.png", "b"}}, o);
  const std::string bytes = read_all(dir / "strip.png");
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(temporary_path_for(dir / "strip.png")));
}

TEST(SnapshotStrip, BadInputIsRefused) {
  const TempDir dir;
  try {
    compose_strip({{dir / "missing.png", ""}});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "text.png") << "not a picture";
  EXPECT_THROW(compose_strip({{dir / "text.png", ""}}), IoError);
  EXPECT_THROW(compose_strip({}), std::invalid_argument);
  write_solid_png(dir / "ok.png", 8, 8, 0, 1, 0);
  StripOptions o;
  o.panel_height = 2;
  EXPECT_THROW(compose_strip({{dir / "ok.png", ""}}, o), std::invalid_argument);
}

}  // namespace
}  // namespace meniscus
