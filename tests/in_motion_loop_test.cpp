// The stochastic loop over in_motion's batch entry (framework/optimize/stochastic_loop.cpp hands
// each task's run of candidates to evaluate_changes(), which in_motion scores frame by frame):
// the same curves and pattern, bit for bit, as scoring one candidate per call, at 1, 2 and 8 threads.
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

// An objective that is `inner` in every respect but the batch entry, which it leaves to the
// interface's default: one evaluate_change() per candidate, as the loop scored them before.
class OneChangePerCall final : public Objective {
 public:
  explicit OneChangePerCall(const Objective& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  int width() const override { return inner_.width(); }
  int height() const override { return inner_.height(); }
  std::unique_ptr<ObjectiveScratch> make_scratch() const override { return inner_.make_scratch(); }
  using Objective::evaluate;
  double evaluate(const Pattern& p, ObjectiveScratch& s) const override { return inner_.evaluate(p, s); }
  double lower_bound() const override { return inner_.lower_bound(); }
  QualityReference quality_reference() const override { return inner_.quality_reference(); }
  double z_divisor() const override { return inner_.z_divisor(); }
  bool supports_changes() const override { return inner_.supports_changes(); }
  std::unique_ptr<ReferenceState> make_reference(const Pattern& p, ObjectiveScratch& s) const override {
    return inner_.make_reference(p, s);
  }
  double evaluate_change(const ReferenceState& st, const Pattern& p, const ChangeSet& c, ObjectiveScratch& s,
                         Footprint* touched) const override {
    return inner_.evaluate_change(st, p, c, s, touched);
  }
  void apply_change(ReferenceState& st, const Pattern& p, const ChangeSet& c, ObjectiveScratch& s) const override {
    inner_.apply_change(st, p, c, s);
  }
  bool has_residual() const override { return inner_.has_residual(); }
  void cell_indices(const Pattern& p, int cell_size, double factor, ObjectiveScratch& s,
                    CellIndices& out) const override {
    inner_.cell_indices(p, cell_size, factor, s, out);
  }
  const ResidualTiles* residual_tiles(const ReferenceState& st) const override { return inner_.residual_tiles(st); }

 private:
  const Objective& inner_;
};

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

TEST(InMotionLoop, BatchesScoreAsOneCandidatePerCallAtOneTwoAndEightThreads) {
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
    const OneChangePerCall one_by_one(obj);
    for (const char* block : {R"({"type": "local_search", "candidates": 64})",
                              R"({"type": "local_search", "candidates": 13, "accept_disjoint": false})"}) {
      const MotionSearch expected = search_in_motion(one_by_one, guide, shapes, block, 1);
      ASSERT_GT(expected.log.z_all.size(), 1000u);
      EXPECT_LT(expected.log.z_reference.back(), expected.log.z_reference.front());
      for (int threads : {1, 2, 8}) {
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
