// "Particles flying off" (validation/flying_particles.hpp) on synthetic CSV frames: two clusters
// and one far particle give exactly one; the largest nearest-neighbour distance is that of the
// clusters; 3D frames, the last frame of a folder, and malformed frames.
#include "meniscus/validation/flying_particles.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "io_test_support.hpp"

namespace meniscus {
namespace {

namespace fs = std::filesystem;
using io_test::TempDir;

constexpr double kDx = 2.5e-4;

// Two square clusters of n x n at spacing `gap` dx (cluster B 10 dx to the right of A), and
// optionally one particle 8 dx above the middle between them.
std::string frame_2d(int n, double gap, bool stray) {
  std::string text = "id,x,y,vx,vy,density,pressure,surface,curvature,nx,ny\n";
  int id = 0;
  for (const double cx : {0.0, 10.0 * kDx}) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        text += fmt::format("{},{:.17g},{:.17g},0,0,1000,0,0,0,0,0\n", id++, cx + i * gap * kDx,
                            j * gap * kDx);
  }
  if (stray) text += fmt::format("{},{:.17g},{:.17g},0,0,1000,0,1,0,0,0\n", id, 5 * kDx, 8 * kDx);
  return text;
}

TEST(FlyingParticles, TwoClustersAndOneFarParticle) {
  const FramePositions f = parse_frame_positions(frame_2d(4, 1.0, true), "frame.csv");
  EXPECT_EQ(f.dimension, 2);
  ASSERT_EQ(f.size(), 33u);
  const FlyingParticles r = count_flying_particles(f, kDx);
  EXPECT_EQ(r.particles, 33u);
  EXPECT_EQ(r.flying, 1u);
  EXPECT_DOUBLE_EQ(r.radius, 2 * kDx);
  EXPECT_NEAR(r.max_nearest_distance, kDx, 1e-12 * kDx);
  // Without the far particle, none; clusters at 1.5 dx spacing: the largest distance is 1.5 dx.
  EXPECT_EQ(count_flying_particles(parse_frame_positions(frame_2d(4, 1.0, false), "f"), kDx).flying,
            0u);
  const FlyingParticles loose =
      count_flying_particles(parse_frame_positions(frame_2d(3, 1.5, false), "f"), kDx);
  EXPECT_EQ(loose.flying, 0u);
  EXPECT_NEAR(loose.max_nearest_distance, 1.5 * kDx, 1e-12 * kDx);
  // At 2.5 dx spacing every particle is alone within 2 dx.
  const FlyingParticles sparse =
      count_flying_particles(parse_frame_positions(frame_2d(3, 2.5, false), "f"), kDx);
  EXPECT_EQ(sparse.flying, 18u);
  EXPECT_TRUE(std::isnan(sparse.max_nearest_distance));
}

TEST(FlyingParticles, ThreeDimensionsAndAParticleVeryFarAway) {
  std::string text = "id,x,y,z,vx,vy,vz,density,pressure,surface,curvature,nx,ny,nz\n";
  int id = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        text += fmt::format("{},{:.17g},{:.17g},{:.17g},0,0,0,1000,0,0,0,0,0,0\n", id++, i * kDx,
                            j * kDx, k * kDx);
  // 10 m away: the cell grid would be far too large; the count still works.
  text += fmt::format("{},10,0,0,0,0,0,1000,0,0,0,0,0,0\n", id);
  const FramePositions f = parse_frame_positions(text, "frame.csv");
  EXPECT_EQ(f.dimension, 3);
  const FlyingParticles r = count_flying_particles(f, kDx);
  EXPECT_EQ(r.particles, 28u);
  EXPECT_EQ(r.flying, 1u);
  EXPECT_NEAR(r.max_nearest_distance, kDx, 1e-12 * kDx);
}

TEST(FlyingParticles, LastFrameOfAFolderAndMalformedFrames) {
  const TempDir dir;
  EXPECT_TRUE(csv_frames(dir.path()).empty());
  fs::create_directories(dir / "frames");
  for (const char* name : {"000002.csv", "000010.csv", "000009.csv", "000011.vtu", "notes.csv"})
    std::ofstream(dir / "frames" / name) << frame_2d(2, 1.0, false);
  const std::vector<fs::path> frames = csv_frames(dir.path());
  ASSERT_EQ(frames.size(), 3u);  // numbered CSV frames only, in order
  EXPECT_EQ(frames[0].filename(), "000002.csv");
  EXPECT_EQ(frames[1].filename(), "000009.csv");
  EXPECT_EQ(frames.back().filename(), "000010.csv");
  EXPECT_EQ(read_frame_positions(frames.back()).size(), 8u);
  EXPECT_THROW(read_frame_positions(dir / "frames" / "none.csv"), std::runtime_error);

  const auto message = [](const std::string& text) {
    try {
      parse_frame_positions(text, "f.csv");
    } catch (const FrameFormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("").find("f.csv: line 1: no header"), std::string::npos);
  EXPECT_NE(message("id,y\n1,2\n").find("no x column"), std::string::npos);
  EXPECT_NE(message("id,x,y\n1,2\n").find("line 2: 2 fields, expected 3"), std::string::npos);
  EXPECT_NE(message("id,x,y\n1,2,abc\n").find("column 'y': `abc`"), std::string::npos);
  EXPECT_THROW(count_flying_particles(parse_frame_positions("id,x,y\n", "f"), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace meniscus
