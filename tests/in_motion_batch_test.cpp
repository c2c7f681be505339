// in_motion's batch entry (framework/animate/in_motion_batch.cpp), which the stochastic loop calls
// on each task's run of candidates: the same z and footprints, bit for bit, as one
// evaluate_change() per candidate, under both bases, with and without the pattern at rest.
#include <gtest/gtest.h>

#include <memory>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

// A change as local_search makes them (one instance moved, added or removed) or any random one.
ChangeSet batch_test_change(Stream& rng, const Pattern& p, int shapes) {
  const auto n = static_cast<std::uint32_t>(p.instances.size());
  ChangeSet c;
  const std::uint32_t kind = rng.below(4);
  if (kind == 0 && n > 0) {
    const auto i = static_cast<std::int32_t>(rng.below(n));
    Instance in = p.instances[static_cast<std::size_t>(i)];
    in.x += rng.normal(0, 3);
    in.y += rng.normal(0, 3);
    in.rotation[2] += rng.normal(0, 10);
    c.replaced.emplace_back(i, in);
  } else if (kind == 1) {
    c.added.push_back(test::random_instance(rng, p.width, p.height, shapes));
  } else if (kind == 2 && n > 0) {
    c.removed.push_back(static_cast<std::int32_t>(rng.below(n)));
  } else {
    c = test::random_change(rng, p, shapes);
  }
  return c;
}

TEST(InMotionBatch, AThousandBatchesScoreAsOneCallPerChangeUnderBothBases) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int batches = 0, with_rest = 0;
  for (std::uint64_t seq = 0; seq < 100; ++seq) {
    const int w = 41 + static_cast<int>(seq % 5) * 11, h = 33 + static_cast<int>(seq % 3) * 13;
    const Image guide = test::random_guide(w, h, seq);
    std::unique_ptr<Objective> base;
    if (seq % 2) base = std::make_unique<MeanAbsDifference>(guide, shapes);
    else base = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    const AnimationOptions motion = test::lively_motion(seq);
    const double rest_weight = seq % 4 == 3 ? 0.25 : 0.0;
    with_rest += rest_weight > 0;
    const auto sampling = seq % 3 ? InMotionObjective::Sampling::Even : InMotionObjective::Sampling::Stratified;
    const InMotionObjective obj(std::move(base), guide_groups(guide, motion), motion, 24,
                                in_motion_times(1 + static_cast<int>(seq % 4), 24, sampling, motion.seed), rest_weight);
    Stream rng(seq, 2, 0, Purpose::Test);
    Pattern ref = test::random_pattern_with_ids(rng, w, h, ns);
    const auto one = obj.make_scratch(), batch = obj.make_scratch();  // the batch's scratch reused
    auto state = obj.make_reference(ref, *one);
    for (int b = 0; b < 10; ++b, ++batches) {
      std::vector<ChangeSet> changes(1 + rng.below(20));
      for (auto& c : changes) c = batch_test_change(rng, ref, ns);
      std::vector<double> z(changes.size(), -1.0), z_alone(changes.size(), -1.0);
      std::vector<Footprint> f(changes.size(), {1, 1, 2, 2}), f_unasked(changes.size(), {1, 1, 2, 2});
      obj.evaluate_changes(*state, ref, changes, *batch, z, f);
      for (std::size_t c = 0; c < changes.size(); ++c) {
        Footprint expected;
        ASSERT_EQ(z[c], obj.evaluate_change(*state, ref, changes[c], *one, &expected))
            << "sequence " << seq << " batch " << b << " change " << c;
        EXPECT_EQ(f[c].x0, expected.x0);
        EXPECT_EQ(f[c].y0, expected.y0);
        EXPECT_EQ(f[c].x1, expected.x1);
        EXPECT_EQ(f[c].y1, expected.y1);
      }
      // Without footprints asked for, the same z and nothing written to them.
      obj.evaluate_changes(*state, ref, changes, *batch, z_alone, {});
      EXPECT_EQ(z_alone, z) << "sequence " << seq << " batch " << b;
      // Move on to another reference now and then: the last instance, removals, additions.
      const std::size_t take = rng.below(static_cast<std::uint32_t>(changes.size()));
      if (rng.uniform() < 0.6) {
        obj.apply_change(*state, ref, changes[take], *one);
        apply_change(ref, changes[take]);
      }
    }
  }
  EXPECT_EQ(batches, 1000);
  EXPECT_EQ(with_rest, 25);
}

TEST(InMotionBatch, APatternWithoutIdsScoresEachChangeWhole) {
  // Keyed by index, the batch falls back to evaluate_change(), which evaluates the changed pattern.
  const ShapeSet shapes = test::builtin_shapes();
  const Image guide = test::random_guide(60, 48, 3);
  const AnimationOptions motion = test::lively_motion(3);
  const InMotionObjective obj(std::make_unique<MeanAbsDifference>(guide, shapes), guide_groups(guide, motion), motion,
                              24, in_motion_times(3, 24, InMotionObjective::Sampling::Even, motion.seed));
  Stream rng(9, 2, 0, Purpose::Test);
  Pattern ref;
  ref.width = 60;
  ref.height = 48;
  for (int i = 0; i < 8; ++i) ref.instances.push_back(test::random_instance(rng, 60, 48, 3));
  const auto scratch = obj.make_scratch();
  const auto state = obj.make_reference(ref, *scratch);
  std::vector<ChangeSet> changes(12);
  for (auto& c : changes) c = batch_test_change(rng, ref, 3);
  std::vector<double> z(changes.size());
  std::vector<Footprint> f(changes.size());
  obj.evaluate_changes(*state, ref, changes, *scratch, z, f);
  for (std::size_t c = 0; c < changes.size(); ++c) {
    Pattern changed;
    apply_change(ref, changes[c], changed);
    EXPECT_EQ(z[c], obj.evaluate(changed, *scratch)) << c;
    EXPECT_EQ(f[c].x1, 60);
    EXPECT_EQ(f[c].y1, 48);
  }
}

}  // namespace
}  // namespace lp
