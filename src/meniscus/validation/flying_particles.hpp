#pragma once
// "Particles flying off": in a particle frame (frames/NNNNNN.csv of a run, csv_frame_writer.hpp),
// the particles that have no other particle within a radius (2 dx by default) are counted as
// detached from the liquid, and the largest nearest-neighbour distance of the others is found.
// Neighbours come from the project's CellList, so the search is O(N).
#include <cstddef>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace meniscus {

// A malformed frame file; the message names the file, the line or column and the reason.
class FrameFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The positions of a frame: columns x, y (and z in 3D) found by their header names, and the
// surface flags when the frame has a `surface` column.
struct FramePositions {
  int dimension = 2;                // 3 when the header has a z column
  std::vector<double> coordinates;  // dimension values per particle, particle-major
  std::vector<unsigned char> surface;  // 1 for a surface particle; empty: no surface column
  std::size_t size() const { return coordinates.size() / static_cast<std::size_t>(dimension); }
};

// Parses the text of a frame; `file` names it in messages. FrameFormatError for no header, no
// x or y column, a row with the wrong number of fields, a coordinate that is not a number or a
// surface flag that is not 0 or 1.
// A last line without its newline is read (frames are written atomically, so it is complete).
FramePositions parse_frame_positions(std::string_view text, const std::filesystem::path& file);
// The same from the file; IoError when it cannot be read.
FramePositions read_frame_positions(const std::filesystem::path& file);

// The frame files DIR/frames/NNNNNN.csv in the order of their numbers (none: empty).
std::vector<std::filesystem::path> csv_frames(const std::filesystem::path& run_dir);

struct FlyingParticles {
  std::size_t particles = 0;
  std::size_t flying = 0;  // no other particle closer than `radius`
  double radius = 0.0;     // m
  // Largest distance from a particle to its nearest other particle, over the particles that
  // are not flying, m (NaN when every particle flies). Flying ones are farther than `radius`.
  double max_nearest_distance = std::numeric_limits<double>::quiet_NaN();
};

// std::invalid_argument for a non-positive spacing or radius factor.
FlyingParticles count_flying_particles(const FramePositions& frame, double spacing,
                                       double radius_in_spacings = 2.0);

}  // namespace meniscus
