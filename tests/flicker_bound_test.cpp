// The flicker bound (framework/animate/flicker_bound.h): a lower bound on a loop's mean frame z
// under mean_abs from the visible motion it shows, checked against z computed frame by frame on
// random mask sequences and at the hand-worked cases where it is exact (what animate writes of it:
// animate_fidelity_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "framework/animate/flicker_bound.h"
#include "framework/objective/density.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {
namespace {

using Mask = std::vector<std::uint8_t>;

// F of one pair of masks, the definition (flicker_bound.h) counted alone: what mask_change's one
// pass over both figures is checked against.
double flicker_cost_counted_alone(const Mask& a, const Mask& b, const std::vector<std::int32_t>& weights,
                                  double divisor) {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) sum += std::abs(weights[i]);
  return static_cast<double>(sum) / divisor;
}

// z of every frame from its mask, exactly as mean_abs sums it (units), and the bound from the masks.
struct LoopFigures {
  double mean_z = 0.0, bound = 0.0, z_lb = 0.0;
};
LoopFigures loop_figures(const Image& guide, const std::vector<Mask>& frames) {
  const MeanAbsDifference m(guide, {});
  const std::size_t n = guide.pixel_count();
  std::int64_t sum_g = 0;
  for (std::int32_t g : m.guide_units()) sum_g += g;
  std::vector<double> flicker;
  double z_sum = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::int64_t num = sum_g;
    for (std::size_t i = 0; i < n; ++i)
      if (frames[k][i]) num += m.pixel_weights()[i];
    z_sum += m.z_of(num);
    flicker.push_back(flicker_cost_counted_alone(frames[(k + frames.size() - 1) % frames.size()], frames[k],
                                                 m.pixel_weights(), m.z_divisor()));
  }
  return {z_sum / static_cast<double>(frames.size()), *flicker_bound(flicker, m.lower_bound()), m.lower_bound()};
}

TEST(FlickerBound, HoldsForRandomLoopsOnRandomGuides) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 9), h = 1 + static_cast<int>(rng() % 7);
    Image guide(w, h, 1);
    const int kind = trial % 3;  // binary, grey, mixed
    for (float& g : guide.data)
      g = kind == 0   ? static_cast<float>(rng() % 2)
          : kind == 1 ? static_cast<float>(rng() % 256) / 255.0f
          : rng() % 2 ? static_cast<float>(rng() % 2)
                      : static_cast<float>(rng() % 256) / 255.0f;
    const int frames = 1 + static_cast<int>(rng() % 12);
    const double p_on = (rng() % 100) / 100.0;
    std::vector<Mask> seq(static_cast<std::size_t>(frames), Mask(guide.pixel_count()));
    for (auto& f : seq)
      for (auto& v : f) v = std::uniform_real_distribution<double>(0, 1)(rng) < p_on;
    const LoopFigures l = loop_figures(guide, seq);
    EXPECT_LE(l.bound, l.mean_z + 1e-12) << "trial " << trial;
    EXPECT_GE(l.bound, l.z_lb);
  }
}

// animate measures the visible motion and the flicker cost of a pair of masks in one pass: the
// same bits as the fraction counted alone and flicker_cost_counted_alone, with and without weights.
TEST(FlickerBound, OnePassGivesTheMotionAndTheFlickerBitForBit) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = trial == 0 ? 0 : 1 + rng() % 5000;
    Mask a(n), b(n);
    std::vector<std::int32_t> w(n);
    const unsigned p = rng() % 101;  // percent of pixels that change
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = rng() % 2;
      b[i] = rng() % 100 < p ? 1 - a[i] : a[i];
      w[i] = static_cast<std::int32_t>(rng() % 131071) - 65535;
    }
    std::size_t changed = 0;
    for (std::size_t i = 0; i < n; ++i) changed += a[i] != b[i];
    const double fraction = n == 0 ? 0.0 : static_cast<double>(changed) / static_cast<double>(n);
    const double divisor = 65535.0 * static_cast<double>(std::max<std::size_t>(n, 1));
    const MaskChange with = mask_change(a, b, &w, divisor), without = mask_change(a, b, nullptr, divisor);
    EXPECT_EQ(with.fraction, fraction) << trial;
    EXPECT_EQ(with.flicker, flicker_cost_counted_alone(a, b, w, divisor)) << trial;
    EXPECT_EQ(without.fraction, fraction) << trial;
    EXPECT_EQ(without.flicker, 0.0) << trial;
  }
}

// Each pixel of a black-and-white guide right in every other frame of an even loop: z = 1/2 in
// every frame, and every pixel changes at every step, so the bound 0 + 1/2 is met exactly.
TEST(FlickerBound, IsExactWhenEveryPixelAlternatesOnABinaryGuide) {
  Image guide(4, 3, 1);
  for (std::size_t i = 0; i < guide.data.size(); ++i) guide.data[i] = static_cast<float>(i % 2);
  std::vector<Mask> seq(6, Mask(12));
  for (std::size_t k = 0; k < seq.size(); ++k)
    for (std::size_t i = 0; i < 12; ++i) seq[k][i] = (i + k) % 2;
  const LoopFigures l = loop_figures(guide, seq);
  EXPECT_EQ(l.z_lb, 0.0);
  EXPECT_DOUBLE_EQ(l.mean_z, 0.5);
  EXPECT_DOUBLE_EQ(l.bound, 0.5);
}

// On a guide of mid grey a change costs nothing: the bound is z_LB whatever moves (to within the
// guide's unit: 0.5 is 32768 / 65535, so |U - 2G| is 1 unit there, not 0).
TEST(FlickerBound, AChangeOnMidGreyCostsNothing) {
  Image guide(5, 5, 1, 0.5f);
  std::vector<Mask> seq(4, Mask(25));
  for (std::size_t k = 0; k < seq.size(); ++k)
    for (std::size_t i = 0; i < 25; ++i) seq[k][i] = (i * 7 + k * 3) % 5 < 2;
  const LoopFigures l = loop_figures(guide, seq);
  EXPECT_NEAR(l.bound, l.z_lb, 1.0 / kGuideUnit);
  EXPECT_NEAR(l.mean_z, l.z_lb, 1.0 / kGuideUnit);
  EXPECT_GT(l.bound, l.z_lb);  // the one unit a change costs at 32768 is counted
}

TEST(FlickerBound, NeedsAFinishedLoop) {
  EXPECT_FALSE(flicker_bound({}, 0.1));
  EXPECT_FALSE(flicker_bound({std::nan(""), 0.2}, 0.1));
  EXPECT_DOUBLE_EQ(*flicker_bound({0.2, 0.4}, 0.1), 0.25);
}

// The bound reads the weights only of an objective that scores a binary render pixel by pixel:
// mean_abs says them (the same it sums), density (blurred) does not.
TEST(FlickerBound, OnlyAPixelByPixelObjectiveGivesItsWeights) {
  Image guide(6, 4, 1, 0.25f);
  const MeanAbsDifference m(guide, {});
  ASSERT_NE(m.binary_pixel_weights(), nullptr);
  EXPECT_EQ(m.binary_pixel_weights(), &m.pixel_weights());
  const Objective& as_objective = m;
  EXPECT_EQ(as_objective.binary_pixel_weights(), &m.pixel_weights());
  const DensityObjective d(guide, {}, 1.0);
  EXPECT_EQ(d.binary_pixel_weights(), nullptr);
}

}  // namespace
}  // namespace lp
