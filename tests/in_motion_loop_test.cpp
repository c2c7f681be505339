// local_search over in_motion (its candidates scored in parallel, an accepted change moving the T
// frames' states in parallel, disjoint moves accepted in turn): the same curves and pattern, bit
// for bit, at 1, 2 and 8 threads, under both bases.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/registry.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

struct MotionSearch {
  test::RunLog log;
  Pattern pattern;
};

MotionSearch search_in_motion(const Objective& objective, const Image& guide, const ShapeSet& shapes,
                              const std::string& block, int threads) {
  auto strategy = make_pipeline(Json::parse(block), "t.json", "/strategy");
  MotionSearch out;
  out.pattern = test::empty_frame(guide.width, guide.height);
  out.pattern.has_ids = true;  // as optimize starts a run: changes scored from their instances
  Budget b;
  b.max_iterations = 120;
  tbb::task_arena arena(threads);
  arena.execute([&] { strategy->run(Problem{objective, guide, shapes, 7}, out.pattern, b, {&out.log}); });
  return out;
}

TEST(InMotionLoop, SameBitsAtOneTwoAndEightThreadsUnderBothBases) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const ShapeSet shapes = test::builtin_shapes();
  AnimationOptions motion;
  motion.group.major = 8;  // visible sway on a small frame
  for (int base = 0; base < 2; ++base) {
    std::unique_ptr<Objective> b;
    if (base == 0) b = std::make_unique<MeanAbsDifference>(guide, shapes);
    else b = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    const InMotionObjective obj(std::move(b), guide_groups(guide, motion), motion, 40,
                                in_motion_times(4, 40, InMotionObjective::Sampling::Even, 1));
    for (const char* block : {R"({"type": "local_search", "candidates": 64})",
                              R"({"type": "local_search", "candidates": 13, "accept_disjoint": false})"}) {
      const MotionSearch expected = search_in_motion(obj, guide, shapes, block, 1);
      ASSERT_GT(expected.log.z_all.size(), 1000u);
      EXPECT_LT(expected.log.z_reference.back(), expected.log.z_reference.front());
      for (int threads : {2, 8, 1}) {
        const MotionSearch got = search_in_motion(obj, guide, shapes, block, threads);
        EXPECT_TRUE(test::same_bits(got.log.z_all, expected.log.z_all)) << base << " " << block << " " << threads;
        EXPECT_TRUE(test::same_bits(got.log.z_reference, expected.log.z_reference)) << block << " " << threads;
        EXPECT_TRUE(test::same_pattern(got.pattern, expected.pattern)) << block << " " << threads;
      }
    }
  }
}

}  // namespace
}  // namespace lp
