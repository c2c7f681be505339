// Where the loop asks its stop rules (before every iteration; z0 also after it, once the
// observers have seen the record), the budget's clock (a hand-driven one, a paused one) and the
// pipeline's stages capped by what the root budget has left.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <thread>
#include <vector>

#include "framework/optimize/pausable_clock.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "strategies/registry.h"
#include "tests/support/hand_clock.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

using test::run_strategy;

// Runs `f` on every record and returns what it says.
struct OnIteration final : Observer {
  explicit OnIteration(std::function<Action(const IterationRecord&)> f) : f(std::move(f)) {}
  Action on_iteration(const IterationRecord& r, const Pattern&) override { return f(r); }
  std::function<Action(const IterationRecord&)> f;
};

Image guide() { return test::soft_guide(96, 96, 0.4, 0.18); }

CellHeuristic cells() {
  CellHeuristic::Options o;
  o.cell_size = 16;
  o.scale_min = 4;
  o.scale_max = 16;
  return CellHeuristic(o);
}

TEST(StopPoints, LimitsAreAskedBeforeAnIterationSoAnObserversStopAtTheLastOneWins) {
  CellHeuristic s = cells();
  OnIteration stop([](const IterationRecord& r) { return r.iteration == 4 ? Action::Stop : Action::Continue; });
  const auto o = run_strategy(s, guide(), Budget{.max_iterations = 5}, 3, {&stop});
  EXPECT_EQ(o.summary.reason, StopReason::ObserverStop);
  EXPECT_EQ(o.summary.iterations, 5);
  const auto p = run_strategy(s, guide(), Budget{.max_iterations = 5}, 3);
  EXPECT_EQ(p.summary.reason, StopReason::IterationLimit);
  EXPECT_EQ(p.summary.iterations, 5);
}

TEST(StopPoints, Z0IsAskedAfterTheObserversAndReplacesTheirStop) {
  CellHeuristic s = cells();
  const auto free = run_strategy(s, guide(), Budget{.max_iterations = 40}, 3);
  std::size_t first = 0;  // the first iteration that lowered z
  while (first < free.log.z_reference.size() && free.log.z_reference[first] >= free.summary.z_initial) ++first;
  ASSERT_LT(first, free.log.z_reference.size());
  const std::int64_t at = static_cast<std::int64_t>(first);
  OnIteration stop([at](const IterationRecord& r) { return r.iteration == at ? Action::Stop : Action::Continue; });
  const auto o = run_strategy(s, guide(), Budget{.z0 = free.log.z_reference[first], .max_iterations = 40}, 3, {&stop});
  EXPECT_EQ(o.summary.reason, StopReason::Converged);
  EXPECT_EQ(o.summary.iterations, at + 1);
}

TEST(StopPoints, TimeIsReadFromTheBudgetsClock) {
  CellHeuristic s = cells();
  test::HandClock clock(100.0);
  std::vector<double> walls;
  OnIteration tick([&](const IterationRecord& r) {
    walls.push_back(r.wall_s);
    clock.now += 1.0;  // every iteration takes one second
    return Action::Continue;
  });
  const auto o = run_strategy(s, guide(), Budget{.max_seconds = 3.5, .clock = &clock}, 3, {&tick});
  EXPECT_EQ(o.summary.reason, StopReason::TimeLimit);
  EXPECT_EQ(o.summary.iterations, 4);
  EXPECT_EQ(walls, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(o.summary.wall_s, 4.0);
}

TEST(StopPoints, APausedIntervalDoesNotCountTowardMaxSeconds) {
  CellHeuristic s = cells();
  // One second per iteration; in iteration 1 an observer stands paused for 100 seconds.
  test::HandClock source(0.0);
  PausableClock clock(source);
  OnIteration hold([&](const IterationRecord& r) {
    if (r.iteration == 1) {
      clock.pause();
      source.now += 100.0;
      clock.resume();
    }
    source.now += 1.0;
    return Action::Continue;
  });
  const auto o = run_strategy(s, guide(), Budget{.max_seconds = 3.5, .clock = &clock}, 3, {&hold});
  EXPECT_EQ(o.summary.reason, StopReason::TimeLimit);
  EXPECT_EQ(o.summary.iterations, 4);
  EXPECT_EQ(o.summary.wall_s, 4.0);
  // The same hold measured on the source counts: the run ends after iteration 1.
  test::HandClock plain(0.0);
  OnIteration hold_plain([&](const IterationRecord& r) {
    plain.now += r.iteration == 1 ? 101.0 : 1.0;
    return Action::Continue;
  });
  const auto p = run_strategy(s, guide(), Budget{.max_seconds = 3.5, .clock = &plain}, 3, {&hold_plain});
  EXPECT_EQ(p.summary.iterations, 2);
}

// What the studio will do: block in an observer with the run's clock paused.
TEST(StopPoints, APauseOnTheSteadyClockIsNotSpent) {
  CellHeuristic s = cells();
  PausableClock clock;
  OnIteration hold([&](const IterationRecord& r) {
    if (r.iteration == 0) {
      clock.pause();
      std::this_thread::sleep_for(std::chrono::milliseconds(400));
      clock.resume();
    }
    return Action::Continue;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const auto o = run_strategy(s, guide(), Budget{.max_seconds = 0.2, .clock = &clock}, 3, {&hold});
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.summary.reason, StopReason::TimeLimit);
  EXPECT_GT(o.summary.iterations, 1);  // it went on after the pause
  EXPECT_GE(o.summary.wall_s, 0.2);
  EXPECT_LE(o.summary.wall_s, elapsed - 0.4);
}

const char* const kTwoStages =
    R"([{"type": "cell_heuristic", "cell_size": 16, "scale_min": 4, "scale_max": 14, "max_iterations": 15},
        {"type": "random_search", "scale_min": 4, "scale_max": 14, "max_iterations": 10}])";

TEST(StopPoints, APipelineStageNeverRunsPastTheRootBudget) {
  auto pipeline = make_pipeline(Json::parse(kTwoStages), "t.json", "/strategy");
  const auto o = run_strategy(*pipeline, guide(), Budget{.max_iterations = 15}, 3);
  EXPECT_EQ(o.summary.iterations, 15);  // the second stage, with a limit of its own, does not run
  EXPECT_EQ(o.log.stage_starts, (std::vector<std::int32_t>{0}));
  const auto p = run_strategy(*pipeline, guide(), Budget{.max_iterations = 18}, 3);
  EXPECT_EQ(p.summary.iterations, 18);  // 15, then the 3 left
  EXPECT_EQ(p.log.stage_starts, (std::vector<std::int32_t>{0, 1}));
  EXPECT_EQ(p.summary.reason, StopReason::IterationLimit);
}

TEST(StopPoints, APipelineStageGetsTheTimeLeftOnTheRootsClock) {
  auto pipeline = make_pipeline(Json::parse(R"([{"type": "cell_heuristic", "cell_size": 16, "max_iterations": 2},
      {"type": "random_search", "max_seconds": 100}])"),
                                "t.json", "/strategy");
  test::HandClock clock(0.0);
  std::vector<double> walls;
  OnIteration tick([&](const IterationRecord& r) {
    walls.push_back(r.wall_s);
    clock.now += 1.0;
    return Action::Continue;
  });
  const auto o = run_strategy(*pipeline, guide(), Budget{.max_seconds = 5.5, .clock = &clock}, 3, {&tick});
  EXPECT_EQ(o.summary.iterations, 6);  // 2, then 4 in the 3.5 s left
  EXPECT_EQ(o.summary.reason, StopReason::TimeLimit);
  EXPECT_EQ(walls, (std::vector<double>{0, 1, 2, 3, 4, 5}));  // the whole run's time, across stages
  test::HandClock late(0.0);
  OnIteration slow([&](const IterationRecord&) {
    late.now += 3.0;
    return Action::Continue;
  });
  const auto p = run_strategy(*pipeline, guide(), Budget{.max_seconds = 5.5, .clock = &late}, 3, {&slow});
  EXPECT_EQ(p.summary.iterations, 2);  // 6 s used: the second stage's own 100 s do not start
  EXPECT_EQ(p.log.stage_starts, (std::vector<std::int32_t>{0}));
}

}  // namespace
}  // namespace lp
