#pragma once
// A strip of snapshots: PNG pictures (a run's snapshots/NNNNNN.png) scaled to one common
// height and set side by side on white, left to right, each with its caption printed under it,
// and an optional title above. For the validation reports (validate-paper), where a strip
// stands for one of the paper's figures of shapes in sequence.
//
// Layout, in pixels: `margin` on every edge; the title line (title_height, only with a title);
// the panels, each panel_height tall and as wide as its picture's aspect ratio makes it (at
// least 1), each centred in a slot as wide as the picture or its caption, whichever is wider,
// slots `gap` apart; under each panel its caption, caption_height tall, lines separated by
// '\n', centred under the panel.
#include <filesystem>
#include <string>
#include <vector>

#include "meniscus/io/png_writer.hpp"  // RgbImage

namespace meniscus {

struct StripPanel {
  std::filesystem::path png;  // the picture
  std::string caption;        // under it; '\n' separates lines
};

struct StripOptions {
  std::string title;       // above the panels; empty: no title line
  int panel_height = 300;  // pixels
  int gap = 10;
  int margin = 10;
  int caption_height = 44;  // room for two lines
  int title_height = 30;
  double font_size = 15.0;
};

// Where a panel's picture landed: its top-left corner and size in the strip.
struct StripRect {
  int x = 0, y = 0, width = 0, height = 0;
};

struct Strip {
  RgbImage image;
  std::vector<StripRect> panels;  // in the order given
};

// The strip. IoError naming the file when a picture cannot be read as a PNG;
// std::invalid_argument for no panels, a panel height below 8 or above 4096, or a strip wider
// than 32767 pixels.
Strip compose_strip(const std::vector<StripPanel>& panels, const StripOptions& options = {});

// The strip encoded as a PNG file.
std::string strip_png_document(const std::vector<StripPanel>& panels,
                               const StripOptions& options = {});

// strip_png_document written atomically (write_file_atomically); IoError on failure.
void write_strip_png(const std::filesystem::path& path, const std::vector<StripPanel>& panels,
                     const StripOptions& options = {});

}  // namespace meniscus
