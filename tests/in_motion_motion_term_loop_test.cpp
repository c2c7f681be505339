// local_search over in_motion with the visible-motion term (visible_motion_term.h): greedy, so the
// reference's z never rises. The term's hinge reads the whole loop's motion, so two changes that
// each lift the motion to the floor are not worth their sum together: the loop must not accept
// several disjoint improving changes at once on their scores against the reference alone
// (objective.h, disjoint_changes_add()). It did, and a demo-sized run's z rose from 0.0454 to 0.0644
// before the convergence rule called it done. It now scores each change it takes beside the best
// again, on the state the ones before it left (stochastic_loop_accept.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include <tbb/task_arena.h>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/registry.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_pattern.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

std::unique_ptr<InMotionObjective> hinged(std::unique_ptr<Objective> base, const Image& guide, const ShapeSet& shapes,
                                          double floor) {
  const AnimationOptions o = test::lively_motion(3);
  auto term = std::make_shared<VisibleMotionTerm>(shapes, guide.width, guide.height, 8.0, floor);
  return std::make_unique<InMotionObjective>(std::move(base), guide_groups(guide, o), o, 40,
                                             in_motion_times(4, 40, InMotionObjective::Sampling::Even, 3), 0.0,
                                             std::move(term));
}

// Beside the log, every reference pattern's z evaluated whole and its instance count.
struct WholeLog : test::RunLog {
  explicit WholeLog(const Objective& o) : objective(o) {}
  Action on_iteration(const IterationRecord& r, const Pattern& reference) override {
    z_whole.push_back(objective.evaluate(reference));
    instances.push_back(static_cast<int>(reference.instances.size()));
    return test::RunLog::on_iteration(r, reference);
  }
  const Objective& objective;
  std::vector<double> z_whole;
  std::vector<int> instances;
};

WholeLog greedy_run(const Objective& objective, const Image& guide, const ShapeSet& shapes, int iterations = 400,
                    int threads = 0) {
  auto strategy = make_pipeline(Json::parse(R"({"type": "local_search", "candidates": 64})"), "t.json", "/strategy");
  Pattern p = test::empty_frame(guide.width, guide.height);
  p.has_ids = true;
  Budget b;
  b.max_iterations = iterations;
  WholeLog log(objective);
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { strategy->run(Problem{objective, guide, shapes, 5}, p, b, {&log}); });
  return log;
}

TEST(InMotionMotionTermLoop, AGreedyRunsZNeverRisesWhereTheHingeBinds) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const ShapeSet shapes = test::builtin_shapes();
  for (int base = 0; base < 2; ++base) {
    for (double floor : {0.01, 0.03, 0.1}) {
      std::unique_ptr<Objective> b;
      if (base == 0) b = std::make_unique<MeanAbsDifference>(guide, shapes);
      else b = std::make_unique<DensityObjective>(guide, shapes, 1.5);
      const auto objective = hinged(std::move(b), guide, shapes, floor);
      EXPECT_FALSE(objective->disjoint_changes_add());
      const test::RunLog log = greedy_run(*objective, guide, shapes);
      ASSERT_GT(log.z_reference.size(), 300u);
      int rises = 0;
      for (std::size_t i = 1; i < log.z_reference.size(); ++i) rises += log.z_reference[i] > log.z_reference[i - 1];
      EXPECT_EQ(rises, 0) << "base " << base << ", floor " << floor;
      EXPECT_LT(log.z_reference.back(), log.z_reference.front());
    }
  }
  // Without the term the frames' sums add: the loop may still take disjoint changes together.
  const InMotionObjective plain(std::make_unique<MeanAbsDifference>(guide, shapes),
                                guide_groups(guide, test::lively_motion(3)), test::lively_motion(3), 40,
                                in_motion_times(4, 40, InMotionObjective::Sampling::Even, 3));
  EXPECT_TRUE(plain.disjoint_changes_add());
  EXPECT_TRUE(MeanAbsDifference(guide, shapes).disjoint_changes_add());
  EXPECT_TRUE(DensityObjective(guide, shapes, 1.5).disjoint_changes_add());
}

// The changes taken beside the best are scored again, so an iteration takes several (an empty start
// adds many at once) and still every reference's z is its whole evaluation, bit for bit, at any
// thread count.
TEST(InMotionMotionTermLoop, AnIterationTakesSeveralChangesEachScoredOnTheStateBeforeIt) {
  const Image guide = test::soft_guide(96, 80, 0.4, 0.25);
  const ShapeSet shapes = test::builtin_shapes();
  for (int base = 0; base < 2; ++base) {
    std::unique_ptr<Objective> b;
    if (base == 0) b = std::make_unique<MeanAbsDifference>(guide, shapes);
    else b = std::make_unique<DensityObjective>(guide, shapes, 1.5);
    const auto objective = hinged(std::move(b), guide, shapes, 0.03);
    const WholeLog log = greedy_run(*objective, guide, shapes, 150);
    ASSERT_EQ(log.z_whole.size(), 150u);
    int most = 1;  // instances added by one iteration
    for (std::size_t i = 0; i < log.z_whole.size(); ++i) {
      ASSERT_EQ(log.z_reference[i], log.z_whole[i]) << "base " << base << ", iteration " << i;
      if (i > 0) most = std::max(most, log.instances[i] - log.instances[i - 1]);
    }
    EXPECT_GE(most, 3) << "base " << base;
    for (int threads : {1, 8}) {
      const WholeLog again = greedy_run(*objective, guide, shapes, 150, threads);
      EXPECT_TRUE(test::same_bits(log.z_reference, again.z_reference)) << "base " << base << ", " << threads;
    }
  }
}

}  // namespace
}  // namespace lp
