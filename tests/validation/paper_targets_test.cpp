// The paper's targets as the issue states them, with their tolerances, each run from its case
// file at full size. They are in the "validation" label (not the default suite): they take
// minutes, and a target not met fails with its number. The measured numbers and the
// investigation are in docs/validation.md. Run with
//   ctest --test-dir build -L validation --output-on-failure
#include <gtest/gtest.h>

#include "../drop_dynamics_support.hpp"

namespace meniscus {
namespace {

using testing::measure_case_file_mode_two;

// The paper's 3224-particle drop (cases/oscillating_drop_2d_3224.toml: R = 4 mm at dx = 0.125 mm,
// aspect ratio 1.1, sigma = 2.5), two periods of 13.0 ms. The paper's max error over its
// sigma sweep is 0.43 %. Measured +0.25 % here (75 s on one core) since the case file's relaxed
// start; validate-paper's six sigmas: +0.16 to +0.30 % (docs/validation/dynamics.md). From the
// packing itself it was up to +0.48 %, at sigma = 3, and this test failed.
TEST(PaperTargets, OscillatingDrop3224WithinThePapersError) {
  const auto m = measure_case_file_mode_two<2>("oscillating_drop_2d_3224.toml", 0.026);
  EXPECT_NEAR(m.rel_error, 0.0, 0.0043);
}

}  // namespace
}  // namespace meniscus
