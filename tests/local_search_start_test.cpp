// local_search's start from the guide (guide_start.h): the shapes' areas as they render, the
// start's coverage on a ramp against the ramp's analytic grey, its instance count against the
// cells' demand, its cap and determinism, when a run uses it, and that a run on a ramp from it
// stalls by the convergence rule at a fraction of the empty start's z (the rule on a clock driven
// by iterations, so the test never reads wall time).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <numbers>

#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/optimize/run_clock.h"
#include "framework/render/shape_loader.h"
#include "strategies/local_search/guide_start.h"
#include "strategies/local_search/local_search.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

ShapeSet three_shapes() { return load_shapes({"builtin:triangle", "builtin:square", "builtin:circle"}); }

// g(x) = (x + 0.5) / w: every grey from black to white, left to right.
Image ramp_guide(int w, int h) {
  Image g(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at(x, y) = static_cast<float>((x + 0.5) / w);
  return g;
}

TEST(GuideStart, MeasuresEachShapesAreaAsItRenders) {
  // Square: its whole bounding square; circle: pi / 4; equilateral triangle, base 1: sqrt(3) / 4.
  EXPECT_NEAR(mean_shape_area(load_shapes({"builtin:square"})), 1.0, 0.02);
  EXPECT_NEAR(mean_shape_area(load_shapes({"builtin:circle"})), std::numbers::pi / 4, 0.02);
  EXPECT_NEAR(mean_shape_area(load_shapes({"builtin:triangle"})), std::sqrt(3.0) / 4, 0.02);
  EXPECT_NEAR(mean_shape_area(three_shapes()), (1.0 + std::numbers::pi / 4 + std::sqrt(3.0) / 4) / 3, 0.02);
}

TEST(GuideStart, CoverageOfARampFollowsItsGrey) {
  const int w = 256, h = 96, bands = 16;
  const ShapeSet shapes = three_shapes();
  Pattern frame = test::empty_frame(w, h);
  // The diffusion alone (the relaxation after it: guide_relax_test.cpp).
  GuideStartSettings diffused{4.5, 100000, {}};
  diffused.relax.sweeps = 0;
  diffused.relax.fit_passes = -1;
  const Pattern p = guide_start(frame, ramp_guide(w, h), shapes, diffused, 3);
  // As many instances as the cells ask for: the ramp's mean grey 0.5 of the frame, in instance areas.
  const double expected = 0.5 * w * h / (mean_shape_area(shapes) * 4.5 * 4.5);
  EXPECT_NEAR(static_cast<double>(p.instances.size()), expected, 0.02 * expected);
  RasterScratch scratch;
  const std::vector<std::uint8_t> mask = render_mask(p, shapes, scratch);
  double previous = 0.0;
  for (int b = 0; b < bands; ++b) {
    const int x0 = b * w / bands, x1 = (b + 1) * w / bands;
    std::int64_t lit = 0;
    for (int y = 0; y < h; ++y)
      for (int x = x0; x < x1; ++x) lit += mask[static_cast<std::size_t>(y) * w + x] != 0;
    const double coverage = static_cast<double>(lit) / ((x1 - x0) * h);
    const double grey = (x0 + x1) / 2.0 / w;  // the band's mean of (x + 0.5) / w
    // Below mid grey the diffused instances barely overlap: coverage is the grey. Above, overlaps
    // leave light for the optimizer's larger adds (measured: 0.71 coverage in the last band).
    if (grey < 0.4) {
      EXPECT_NEAR(coverage, grey, 0.05) << "band " << b;
    }
    EXPECT_GT(coverage, previous - 0.04) << "band " << b;
    previous = coverage;
  }
  EXPECT_GT(previous, 0.6);
}

}  // namespace
}  // namespace lp

namespace lp {
namespace {

TEST(GuideStart, KeepsToItsCapAndItsSeed) {
  const ShapeSet shapes = three_shapes();
  Pattern frame = test::empty_frame(128, 64);
  frame.has_ids = true;
  const Image guide = ramp_guide(128, 64);
  const Pattern a = guide_start(frame, guide, shapes, {4.5, 100000, {}}, 5),
                b = guide_start(frame, guide, shapes, {4.5, 100000, {}}, 5);
  const Pattern other = guide_start(frame, guide, shapes, {4.5, 100000, {}}, 6);
  EXPECT_TRUE(test::same_pattern(a, b));
  EXPECT_FALSE(test::same_pattern(a, other));
  for (std::size_t i = 0; i < a.instances.size(); ++i) ASSERT_EQ(a.instances[i].id, i);
  // A cap below the demand scales it down: still the ramp's shape, at the cap's count.
  const Pattern capped = guide_start(frame, guide, shapes, {4.5, 60, {}}, 5);
  EXPECT_LE(capped.instances.size(), 60u);
  EXPECT_GE(capped.instances.size(), 55u);
  double left = 0, right = 0;
  for (const Instance& in : capped.instances) (in.x < 64 ? left : right) += 1;
  EXPECT_LT(left * 2, right);  // the left half holds a quarter of the ramp's light
}

}  // namespace
}  // namespace lp

namespace lp {
namespace {

// Seconds that advance by one millisecond an iteration: the convergence rule read in iterations.
struct IterationClock final : RunClock, Observer {
  std::atomic<std::int64_t> done{0};
  double seconds() const override { return static_cast<double>(done.load()) * 1e-3; }
  Action on_iteration(const IterationRecord& r, const Pattern&) override {
    done = r.iteration + 1;
    return Action::Continue;
  }
};

struct StartRun {
  RunSummary summary;
  std::size_t start_instances = 0;
};

StartRun run_from(const std::string& block, const Objective& objective, const Image& guide, const Budget& budget,
                  Observer* extra = nullptr) {
  const ShapeSet shapes = three_shapes();
  LocalSearch ls(LocalSearch::Options::from_json(Json::parse(block), "t", "/strategy"));
  struct First : Observer {
    std::size_t n = 0;
    void begin(const RunInfo& info, const Pattern&) override { n = static_cast<std::size_t>(info.instances_initial); }
  } first;
  Pattern p = test::empty_frame(guide.width, guide.height);
  Observers observers{&first};
  if (extra) observers.push_back(extra);
  StartRun out;
  out.summary = ls.run(Problem{objective, guide, shapes, 11}, p, budget, observers);
  out.start_instances = first.n;
  return out;
}

TEST(LocalSearchStart, TheGuideStartIsTakenOnlyWhereTheObjectiveBlurs) {
  const Image guide = ramp_guide(128, 48);
  const ShapeSet shapes = three_shapes();
  const DensityObjective blurred(guide, shapes, 3.0);
  const MeanAbsDifference mean_abs(guide, shapes);
  Budget one;
  one.max_iterations = 1;
  EXPECT_GT(run_from(R"({"start": "guide"})", blurred, guide, one).start_instances, 100u);
  EXPECT_EQ(run_from(R"({"start": "empty"})", blurred, guide, one).start_instances, 0u);
  EXPECT_EQ(run_from(R"({"start": "guide"})", mean_abs, guide, one).start_instances, 0u);  // scored unblurred: empty
}

}  // namespace
}  // namespace lp

namespace lp {
namespace {

// The convergence rule's default (2 s window, 10% of the run, 1e-4) on the iteration clock: 2,000
// iterations at first. The guide start, relaxed into blue noise and sized to the grey, stalls
// below a fifth of the z the empty start reaches in 40,000 iterations (0.0432). The adaptive move
// mix (move_mix.h) stalls sooner than the fixed mix, near the z the fixed mix ends at: on this
// small ramp, seeds 1-6 and 11, the default mix (a window of 1,000 iterations, floor 0.1) stalled
// in 39-83% of the fixed mix's iterations, at 0.96-1.14 x its z (seed 11: 14,389 iterations, z
// 0.00424, against 34,450 and 0.00397). Which ends lower depends on the seed; the mix earns its
// place on the bundled guides (benchmarks/RESULTS.md, 2026-12-25).
TEST(LocalSearchStart, OnARampTheGuideStartStallsBelowAFifthOfTheEmptyStartsZAndTheMixSooner) {
  const Image guide = ramp_guide(128, 32);
  const DensityObjective objective(guide, three_shapes(), 3.0);
  auto run = [&](const char* block) {
    IterationClock clock;
    Budget b;
    b.clock = &clock;
    b.max_seconds = 40.0;  // 40,000 iterations
    b.converge = true;
    return run_from(block, objective, guide, b, &clock).summary;
  };
  const RunSummary guided = run(R"({"candidates": 32, "start": "guide"})");
  const RunSummary empty = run(R"({"candidates": 32, "start": "empty"})");
  EXPECT_EQ(guided.reason, StopReason::Stalled);
  EXPECT_LT(guided.z_final, empty.z_final / 5);
  const RunSummary fixed = run(R"({"candidates": 32, "start": "guide", "mix": "fixed"})");
  EXPECT_EQ(fixed.reason, StopReason::Stalled);
  EXPECT_LT(guided.iterations, fixed.iterations);
  EXPECT_LT(guided.z_final, fixed.z_final * 1.15) << fixed.z_final;
}

}  // namespace
}  // namespace lp
