// The paper's reduced targets, as the issue states them, with their tolerances. They are in the
// "validation" label (not the default suite) because this code does not meet them yet: the
// measured numbers and the investigation are in docs/validation.md. Run them with
//   ctest --test-dir build -L validation --output-on-failure
#include <gtest/gtest.h>

#include "../drop_dynamics_support.hpp"

namespace meniscus {
namespace {

using testing::measure_mode_two;
using testing::surface_drop_case;

// Measured: +11.2 % (827 particles, relaxed fill, continuity density, shifting 0.01).
TEST(PaperTargets, OscillatingDrop798OnePeriodWithinThreePercent) {
  // cases/oscillating_drop_2d.toml: R = 4 mm, dx = 0.25 mm, aspect ratio 1.1, one period.
  const Case c = surface_drop_case(2, 4.0e-3, 2.5e-4, 1.1);
  const auto m = measure_mode_two<2>(c, 0.0135);
  EXPECT_NEAR(m.rel_error, 0.0, 0.03);
}

}  // namespace
}  // namespace meniscus
