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

TEST(PaperTargets, OscillatingDrop798OnePeriodWithinThreePercent) {
  // cases/oscillating_drop_2d.toml: R = 4 mm, dx = 0.25 mm, aspect ratio 1.1, one period.
  const Case c = surface_drop_case(2, 4.0e-3, 2.5e-4, 1.1);
  const auto m = measure_mode_two<2>(c, 0.0135);
  EXPECT_NEAR(m.rel_error, 0.0, 0.03);
}

TEST(PaperTargets, OscillatingDrop3dReducedWithinFivePercent) {
  // R = 3.42 mm at dx = 0.5 mm (about 1340 particles), aspect ratio 1.1, 1.3 periods.
  const Case c = surface_drop_case(3, 3.42e-3, 5.0e-4, 1.1);
  const auto m = measure_mode_two<3>(c, 0.0115);
  EXPECT_NEAR(m.rel_error, 0.0, 0.05);
}

}  // namespace
}  // namespace meniscus
