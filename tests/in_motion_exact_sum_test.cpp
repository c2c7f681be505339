// in_motion over a base with exact sums (mean_abs, density): z is the frames' integer sums added
// and divided once, on every way in, so it does not depend on the order of summing and a change
// whose frames cancel (its sums add to the reference's) scores exactly the reference's z. The
// frames' sums are found here without the objective's sums: from the mask for mean_abs, from each
// frame's z (S = z x divisor, exact far below 2^51) for density.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

std::unique_ptr<InMotionObjective> exact_in_motion(std::unique_ptr<Objective> base, const Image& guide, int frames,
                                                   std::uint64_t seed) {
  const AnimationOptions o = test::lively_motion(seed);
  return std::make_unique<InMotionObjective>(std::move(base), guide_groups(guide, o), o, 24,
                                             in_motion_times(frames, 24, InMotionObjective::Sampling::Even, o.seed));
}

// Frame k's integer sum, the slow way: mean_abs's sum |G - U M| from the posed pattern's mask.
std::int64_t exact_sum_of_mask(const InMotionObjective& obj, const Image& guide, const ShapeSet& shapes,
                               const Pattern& p, std::size_t k) {
  Pattern posed;
  obj.pose(p, k, posed);
  RasterScratch raster;
  const std::vector<std::uint8_t> mask = render_mask(posed, shapes, raster);
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const std::int64_t g = to_guide_units(guide.data[i]);
    sum += mask[i] ? kGuideUnit - g : g;
  }
  return sum;
}

// Each frame's integer sum of `p`.
std::vector<std::int64_t> exact_frame_sums(const InMotionObjective& obj, const Image& guide, const ShapeSet& shapes,
                                           const Pattern& p) {
  std::vector<std::int64_t> s;
  const std::vector<double> z = obj.frame_z(p);
  for (std::size_t k = 0; k < z.size(); ++k) {
    if (dynamic_cast<const MeanAbsDifference*>(&obj.base())) s.push_back(exact_sum_of_mask(obj, guide, shapes, p, k));
    else s.push_back(std::llround(z[k] * obj.base().z_divisor()));
  }
  return s;
}

// The exact mean: the sums added as integers, one division.
double exact_frames_mean(const InMotionObjective& obj, const std::vector<std::int64_t>& sums) {
  std::int64_t total = 0;
  for (std::int64_t s : sums) total += s;
  return static_cast<double>(total) / (static_cast<double>(sums.size()) * obj.base().z_divisor());
}

// What summing the frames' rounded z gave before (the defect): to show the cancelling cases test it.
double rounded_frames_mean(const std::vector<double>& z) {
  double sum = 0.0;
  for (double v : z) sum += v;
  return sum / static_cast<double>(z.size());
}

std::unique_ptr<Objective> exact_sum_base(int base, const Image& guide, const ShapeSet& shapes) {
  if (base == 0) return std::make_unique<MeanAbsDifference>(guide, shapes);
  return std::make_unique<DensityObjective>(guide, shapes, 1.5);  // blurred everywhere
}

TEST(InMotionExactSum, ZIsTheFramesIntegerSumsDividedOnceOnEveryWayIn) {
  const ShapeSet shapes = test::builtin_shapes();
  int rounded_differs = 0;
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    const int w = 48 + static_cast<int>(seq % 3) * 9, h = 40 + static_cast<int>(seq % 2) * 7;
    const Image guide = test::random_guide(w, h, seq);
    const auto obj = exact_in_motion(exact_sum_base(static_cast<int>(seq % 2), guide, shapes), guide,
                                     3 + static_cast<int>(seq % 6), seq);
    Stream rng(seq, 2, 0, Purpose::Test);
    Pattern ref = test::random_pattern_with_ids(rng, w, h, static_cast<int>(shapes.size()));
    const auto scratch = obj->make_scratch();
    auto state = obj->make_reference(ref, *scratch);
    ASSERT_EQ(state->z, exact_frames_mean(*obj, exact_frame_sums(*obj, guide, shapes, ref))) << seq;
    for (int step = 0; step < 25; ++step) {
      const ChangeSet c = test::random_change(rng, ref, static_cast<int>(shapes.size()));
      Pattern changed;
      apply_change(ref, c, changed);
      const double expected = exact_frames_mean(*obj, exact_frame_sums(*obj, guide, shapes, changed));
      rounded_differs += rounded_frames_mean(obj->frame_z(changed)) != expected;
      ASSERT_EQ(obj->evaluate(changed, *scratch), expected) << "sequence " << seq << " step " << step;
      ASSERT_EQ(obj->evaluate_change(*state, ref, c, *scratch), expected) << "sequence " << seq << " step " << step;
      if (step % 2) {
        obj->apply_change(*state, ref, c, *scratch);
        ref = changed;
        ASSERT_EQ(state->z, expected) << "sequence " << seq << " step " << step;
      }
    }
    EXPECT_EQ(obj->make_reference(ref, *scratch)->z, state->z) << seq;
  }
  EXPECT_GT(rounded_differs, 0);  // the frames' rounded z summed would have failed here
}

// A uniform light guide and small instances: a nudge of one instance changes each frame's covered
// pixels by a few, often by amounts that cancel over the frames. Those changes, and replacing an
// instance by itself, must score exactly the reference's z.
TEST(InMotionExactSum, AChangeWhoseFramesCancelScoresTheReferenceExactly) {
  const ShapeSet shapes = test::builtin_shapes();
  const int w = 64, h = 48;
  Image guide = test::random_guide(w, h, 1);
  for (float& g : guide.data) g = 0.95f;
  for (int base = 0; base < 2; ++base) {
    int cancelling = 0, rounded_differs = 0;
    for (std::uint64_t seq = 0; seq < 30; ++seq) {
      const auto obj = exact_in_motion(exact_sum_base(base, guide, shapes), guide, 2 + static_cast<int>(seq % 2), seq);
      Pattern ref = test::random_pattern(w, h, 12, 2.0, 5.0, seq);
      ref.has_ids = true;
      for (std::size_t i = 0; i < ref.instances.size(); ++i) ref.instances[i].id = 2 * i + 1;
      const auto scratch = obj->make_scratch();
      const auto state = obj->make_reference(ref, *scratch);
      const std::vector<std::int64_t> ref_sums = exact_frame_sums(*obj, guide, shapes, ref);
      Stream rng(seq, 3, 0, Purpose::Test);
      for (int step = 0; step < 60; ++step) {
        const int i = static_cast<int>(rng.below(static_cast<std::uint32_t>(ref.instances.size())));
        ChangeSet c;
        c.replaced.push_back({i, ref.instances[static_cast<std::size_t>(i)]});
        ASSERT_EQ(obj->evaluate_change(*state, ref, c, *scratch), state->z) << "itself, " << base << " " << seq;
        Instance& moved = c.replaced.back().second;
        moved.x += rng.uniform() - 0.5;
        moved.y += rng.uniform() - 0.5;
        moved.rotation[2] += 20.0 * (rng.uniform() - 0.5);
        Pattern changed;
        apply_change(ref, c, changed);
        const std::vector<std::int64_t> sums = exact_frame_sums(*obj, guide, shapes, changed);
        std::int64_t d = 0;
        for (std::size_t k = 0; k < sums.size(); ++k) d += sums[k] - ref_sums[k];
        if (d != 0 || sums == ref_sums) continue;  // not a change whose frames cancel
        ++cancelling;
        rounded_differs += rounded_frames_mean(obj->frame_z(changed)) != rounded_frames_mean(obj->frame_z(ref));
        ASSERT_EQ(obj->evaluate_change(*state, ref, c, *scratch), state->z) << base << " " << seq << " " << step;
        ASSERT_EQ(obj->evaluate(changed, *scratch), state->z) << base << " " << seq << " " << step;
      }
    }
    EXPECT_GE(cancelling, 20) << "base " << base;
    EXPECT_GT(rounded_differs, 0) << "base " << base;  // the rounded sum would have scored some of them apart
  }
}

}  // namespace
}  // namespace lp
