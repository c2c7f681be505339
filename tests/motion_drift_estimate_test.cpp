// The drift estimate of a moving pattern (framework/animate/motion_drift_estimate.h) against a
// brute force over every still render, and in_motion's z_est against the base's z_LB.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/animate/motion_drift_estimate.h"
#include "framework/core/rng.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using Shifts = std::vector<std::vector<std::array<int, 2>>>;

std::vector<std::int32_t> random_values(int n, int unit, std::uint64_t seed) {
  Stream rng(seed, 2, 0, Purpose::Test);
  std::vector<std::int32_t> v(static_cast<std::size_t>(n));
  for (auto& x : v) x = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(unit + 1)));
  return v;
}

const auto one_group = [](int, int) { return 0; };

// The best binary still render (over the frame grown by the largest shift, 20 pixels here) in
// the moving frames, pixel p of frame k showing the still pixel p - shift of p's group: all 2^20.
double best_still_render(const std::vector<std::int32_t>& g, int unit, const std::function<int(int, int)>& group_of,
                         const Shifts& shifts) {
  const int w = 3, h = 2, margin = 1, ew = w + 2 * margin, cells = ew * (h + 2 * margin);
  long best = std::numeric_limits<long>::max();
  for (std::uint32_t u = 0; u < (1u << cells); ++u) {
    long cost = 0;
    for (std::size_t k = 0; k < shifts[0].size(); ++k)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const auto& s = shifts[static_cast<std::size_t>(group_of(x, y))][k];
          const int qx = x - s[0] + margin, qy = y - s[1] + margin;
          const int lit = (u >> (qy * ew + qx)) & 1;
          cost += std::abs(lit * unit - g[static_cast<std::size_t>(y) * w + x]);
        }
    best = std::min(best, cost);
  }
  return double(best) / (double(shifts[0].size()) * w * h * unit);
}

// Where the render moves so, the drift cost is exactly the best any still render does: one
// group, and two groups meeting between the first and second column.
TEST(MotionDrift, ByWholePixelsItIsTheBestOfEveryStillRender) {
  const int w = 3, h = 2, unit = 4;
  const Shifts one = {{{0, 0}, {1, 0}, {0, 1}, {-1, 1}}};
  const Shifts two = {{{0, 0}, {1, 0}, {0, 1}, {-1, 1}}, {{0, 0}, {-1, -1}, {1, 0}, {0, -1}}};
  const auto halves = [](int x, int) { return x < 1 ? 0 : 1; };
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    const auto g = random_values(w * h, unit, seed);
    const DriftTarget t{w, h, &g, double(unit), nullptr};
    EXPECT_NEAR(motion_drift_cost(t, one_group, one), best_still_render(g, unit, one_group, one), 1e-12) << seed;
    EXPECT_NEAR(motion_drift_cost(t, halves, two), best_still_render(g, unit, halves, two), 1e-12) << seed;
  }
}

// Blurred pixels take the best grey, crisp ones the better of lit and dark: each still pixel
// against a search over both, gathering the pixels it is seen at by a search over the frames.
TEST(MotionDrift, BlurredPixelsTakeTheBestGrey) {
  const int w = 5, h = 4, unit = 100, m = 2;
  const auto g = random_values(w * h, unit, 7);
  std::vector<std::uint8_t> binary(g.size());
  for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = i % 3 == 0;
  const Shifts shifts = {{{0, 0}, {2, 0}, {1, -1}}, {{0, 0}, {-1, 1}, {0, 2}}};
  const auto group_of = [](int x, int y) { return (x + y) % 2; };
  const DriftTarget t{w, h, &g, double(unit), &binary};
  double expected = 0.0;
  for (int qy = -m; qy < h + m; ++qy)
    for (int qx = -m; qx < w + m; ++qx) {
      double best = std::numeric_limits<double>::infinity();
      for (int lit = 0; lit <= 1; ++lit)
        for (int grey = 0; grey <= unit; ++grey) {  // the best grey is one of the values met
          double c = 0.0;
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
              for (const auto& s : shifts[static_cast<std::size_t>(group_of(x, y))]) {
                if (x - s[0] != qx || y - s[1] != qy) continue;
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                c += std::abs((binary[i] ? lit * unit : grey) - g[i]);
              }
          best = std::min(best, c);
        }
      expected += best;
    }
  EXPECT_NEAR(motion_drift_cost(t, group_of, shifts), expected / (3.0 * w * h * unit), 1e-12);
}

TEST(MotionDrift, WithoutMotionItIsMeanAbsLowerBound) {
  const Image guide = test::random_guide(37, 29, 4);
  const MeanAbsDifference m(guide, test::builtin_shapes());
  const DriftTarget t{37, 29, &m.guide_units(), double(kGuideUnit), nullptr};
  EXPECT_NEAR(motion_drift_cost(t, one_group, Shifts{{{0, 0}, {0, 0}}}), m.lower_bound(), 1e-12);
}

// in_motion reports z_est beside the base's proven z_LB: equal to it when nothing moves, above
// it when the groups sway across the guide's edges.
TEST(MotionDrift, InMotionReportsTheEstimateBesideTheProvenBound) {
  const Image guide = test::random_guide(48, 40, 9);
  for (const bool moving : {false, true}) {
    AnimationOptions o;
    o.groups = 3;
    if (!moving) o.group.major = o.group.minor = 0.0;
    o.instance.offset = 0.0;
    o.instance.rotation = {0.0, 0.0, 0.0};
    InMotionObjective obj(std::make_unique<MeanAbsDifference>(guide, test::builtin_shapes()), guide_groups(guide, o), o,
                          150, in_motion_times(8, 150, InMotionObjective::Sampling::Even, 1));
    const QualityReference r = obj.quality_reference();
    EXPECT_EQ(r.label, "z_est");
    EXPECT_FALSE(r.proven);
    EXPECT_NE(r.kind.find("z_LB = "), std::string::npos) << r.kind;
    if (moving) EXPECT_GT(r.value, obj.lower_bound() * 1.01);
    else EXPECT_NEAR(r.value, obj.lower_bound(), 1e-12);
  }
}

}  // namespace
}  // namespace lp
