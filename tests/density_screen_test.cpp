// density's screening (density.h, screen_change): a change is first bounded from below by its
// flips and the state's lift, then by that bound plus what it leaves out near the flips, and scored
// in full only where the bound lets the sum fall. Against full evaluation on random changes, and
// the lift against one built afresh; local_search's path is the same bits with and without it.
#include <gtest/gtest.h>

#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_state.h"
#include "strategies/registry.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

const std::vector<std::int32_t>& lift(const ReferenceState& s) { return static_cast<const DensityState&>(s).lift; }

TEST(DensityScreen, ABoundNeverPassesTheExactZAndHidesNoImprovement) {
  const int w = 64, h = 40;
  const ShapeSet shapes = test::builtin_shapes();
  int screened = 0, not_lower = 0;
  for (std::uint64_t seq = 1; seq <= 40; ++seq) {
    for (const auto edges : {DensityObjective::Edges::Crisp, DensityObjective::Edges::Blurred}) {
      const DensityObjective obj(test::half_grey_half_binary(w, h, 40, seq), shapes,
                                 {.sigma = seq % 2 ? 1.5 : 3.0, .edges = edges});
      Stream rng(seq, 7, 0, Purpose::Test);
      Pattern ref = test::random_pattern_with_ids(rng, w, h, 3);
      const auto scratch = obj.make_scratch();
      auto state = obj.make_reference(ref, *scratch);
      obj.prepare_screening(*state, *scratch);
      for (int step = 0; step < 250; ++step) {
        const ChangeSet c = test::random_change(rng, ref, 3);
        if (!score_change_incrementally(c, ref.instances.size())) continue;
        const double exact = obj.evaluate_change(*state, ref, c, *scratch);
        Footprint touched, touched_exact;
        const double screen = obj.screen_change(*state, ref, c, *scratch, &touched);
        obj.evaluate_change(*state, ref, c, *scratch, &touched_exact);
        EXPECT_EQ(touched.x0, touched_exact.x0);
        EXPECT_EQ(touched.y1, touched_exact.y1);
        if (exact < state->z) {
          ASSERT_EQ(screen, exact) << "an improving change is scored exactly; sequence " << seq << " step " << step;
        } else {
          ++not_lower;
          ASSERT_GE(screen, state->z) << "sequence " << seq << " step " << step;
          ASSERT_LE(screen, exact) << "sequence " << seq << " step " << step;
          screened += screen != exact;
        }
        if (rng.uniform() < 0.6) {
          obj.apply_change(*state, ref, c, *scratch);
          apply_change(ref, c);
        }
      }
      const auto fresh = obj.make_reference(ref, *scratch);
      obj.prepare_screening(*fresh, *scratch);
      ASSERT_EQ(lift(*state), lift(*fresh)) << "the lift kept up to date is the lift made afresh; sequence " << seq;
    }
  }
  // Screening must actually bound (not score) some of the changes that do not lower z: 12% of
  // these random ones, which change up to all instances at once (local_search's moves: half).
  EXPECT_GT(screened, not_lower / 20) << screened << " of " << not_lower;
}

// A hand-checked case, blurred everywhere (sigma 1.5, radius 5): grey in columns 0-11, black
// right of them, one square lit at x = 18. Its blurred guide reaches column 16, so every residual
// from column 17 on is at most 0 and the lift (their signs blurred back) is at most 0 from column
// 22 on; deep in the unlit grey it is positive. Lighting more at x = 20 can only raise z.
TEST(DensityScreen, ALitPixelOnBlackIsProvedNoBetterToLightMore) {
  const ShapeSet shapes = test::builtin_shapes();
  Image g(24, 24, 1, 0.0f);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 12; ++x) g.data[static_cast<std::size_t>(y) * 24 + x] = 0.5f;
  const DensityObjective obj(g, shapes, {.sigma = 1.5, .edges = DensityObjective::Edges::Blurred});
  Pattern ref = test::empty_frame(24, 24);
  Instance lit;
  lit.x = 18, lit.y = 12, lit.scale = 3, lit.shape = 1;
  ref.instances.push_back(lit);
  const auto scratch = obj.make_scratch();
  const auto state = obj.make_reference(ref, *scratch);
  EXPECT_TRUE(lift(*state).empty()) << "a state keeps no lift until a loop prepares it for screening";
  obj.prepare_screening(*state, *scratch);
  ChangeSet more;
  lit.x = 20;
  more.added.push_back(lit);
  const double exact = obj.evaluate_change(*state, ref, more, *scratch);
  const double screen = obj.screen_change(*state, ref, more, *scratch);
  EXPECT_GT(exact, state->z);
  EXPECT_GE(screen, state->z);
  EXPECT_LE(screen, exact);
  const auto& l = lift(*state);
  for (int y = 0; y < 24; ++y) {
    for (int x = 22; x < 24; ++x) EXPECT_LE(l[static_cast<std::size_t>(y) * 24 + x], 0) << x << "," << y;
    for (int x = 0; x < 6; ++x) EXPECT_GT(l[static_cast<std::size_t>(y) * 24 + x], 0) << x << "," << y;
  }
}

TEST(DensityScreen, LocalSearchTakesTheSamePathWithAndWithoutIt) {
  const Image guide = test::soft_guide(80, 60, 0.4, 0.3);
  const ShapeSet shapes = test::builtin_shapes();
  const DensityObjective obj(guide, shapes, 2.0);
  test::StrategyRun runs[2];
  for (int screen = 0; screen < 2; ++screen) {
    auto strategy =
        make_pipeline(Json::parse(screen ? R"({"type": "local_search", "candidates": 32})"
                                         : R"({"type": "local_search", "candidates": 32, "screen": false})"),
                      "t.json", "/strategy");
    Pattern p = test::empty_frame(guide.width, guide.height);
    Budget b;
    b.max_iterations = 600;
    test::StrategyRun& r = runs[screen];
    r.summary = strategy->run(Problem{obj, guide, shapes, 3}, p, b, {&r.log});
    r.pattern = p;
  }
  EXPECT_TRUE(test::same_bits(runs[0].log.z_reference, runs[1].log.z_reference));
  EXPECT_TRUE(test::same_pattern(runs[0].pattern, runs[1].pattern));
  EXPECT_LT(runs[1].log.z_reference.back(), runs[1].log.z_reference.front());
  // Only rejected candidates' recorded z may differ, and then only downwards (bounds).
  ASSERT_EQ(runs[0].log.z_all.size(), runs[1].log.z_all.size());
  int lower = 0;
  for (std::size_t i = 0; i < runs[0].log.z_all.size(); ++i) {
    EXPECT_LE(runs[1].log.z_all[i], runs[0].log.z_all[i]);
    lower += runs[1].log.z_all[i] < runs[0].log.z_all[i];
  }
  EXPECT_GT(lower, 0);
}

}  // namespace
}  // namespace lp
