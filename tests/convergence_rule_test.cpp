// The convergence rule (framework/optimize/rule_stalled.h): on hand-made sequences of loop
// states, where it must stop and where it must not, with the stop times worked out by hand;
// where make_stop_rules adds it; and whole runs on a hand-driven clock, a single strategy and a
// pipeline whose first stage stalls.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "framework/optimize/rule_stalled.h"
#include "framework/optimize/stop_rules.h"
#include "strategies/local_search/local_search.h"
#include "strategies/registry.h"
#include "tests/support/hand_clock.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

constexpr StopPoint kBefore = StopPoint::BeforeIteration, kAfter = StopPoint::AfterIteration;

LoopState before(double seconds, double z) { return LoopState{kBefore, 0, 1, seconds, z, z}; }

// Feeds the rule one state every `step` seconds (a power of two, so the times are exact) with
// z = z_of(t) until it stops or `until` passes; the time it stopped at, or -1.
double first_stop(StalledRule& rule, const std::function<double(double)>& z_of, double step, double until) {
  for (double t = 0; t <= until; t += step)
    if (rule.check(before(t, z_of(t)))) return t;
  return -1;
}

TEST(StalledRule, StopsTheWindowAfterTheLastImprovement) {
  // z falls until 3 s, then stays: the 2 s window starting at 3 s first sees no improvement at 5 s.
  StalledRule rule(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                rule, [](double t) { return 0.5 - 0.05 * std::min(t, 3.0); }, 0.125, 100),
            5.0);
}

TEST(StalledRule, ALongRunNeedsALongerStall) {
  // Last improvement at 40 s: the window is 10% of the elapsed time, so its start t - 0.1 t
  // passes 40 s only at t = 44.44 s, seen at the next check, 44.5 s (2 s would have said 42).
  StalledRule rule(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                rule, [](double t) { return 0.5 - 0.005 * std::min(t, 40.0); }, 0.25, 100),
            44.5);
}

TEST(StalledRule, DoesNotStopARunThatStillImproves) {
  // 1% a second for a minute: every window improves by far more than 1e-4.
  StalledRule rule(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                rule, [](double t) { return 0.5 * std::pow(0.99, t); }, 0.125, 60),
            -1);
  // Rare but real improvements: a step of 1% every 1.5 s, always inside a 2 s window.
  StalledRule steps(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                steps, [](double t) { return 0.5 * std::pow(0.99, std::floor(t / 1.5)); }, 0.125, 15),
            -1);
}

TEST(StalledRule, ImprovementsBelowTheThresholdAreAStall) {
  // 1e-5 of z per second: 2e-5 over the window, under 1e-4; it stops as soon as the run is 2 s old.
  StalledRule rule(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                rule, [](double t) { return 0.5 * (1 - 1e-5 * t); }, 0.125, 60),
            2.0);
  // The same run against threshold 0 improves: any gain counts.
  StalledRule any(2.0, 0.1, 0.0);
  EXPECT_EQ(first_stop(
                any, [](double t) { return 0.5 * (1 - 1e-5 * t); }, 0.125, 60),
            -1);
  // 1e-4 of z per second is 2e-4 over the window: above the threshold, it goes on.
  StalledRule above(2.0, 0.1, 1e-4);
  EXPECT_EQ(first_stop(
                above, [](double t) { return 0.5 * (1 - 1e-4 * t); }, 0.125, 60),
            -1);
}

TEST(StalledRule, NeitherAYoungRunNorTheAfterIterationPointIsStopped) {
  StalledRule rule(2.0, 0.1, 1e-4);
  EXPECT_EQ(rule.check(before(0.0, 0.3)), std::nullopt);
  EXPECT_EQ(rule.check(before(1.999, 0.3)), std::nullopt);  // flat, but younger than its window
  EXPECT_EQ(rule.check(LoopState{kAfter, 9, 9, 1.999, 0.3, 0.3}), std::nullopt);
  EXPECT_EQ(rule.check(before(2.0, 0.3)), StopReason::Stalled);
  EXPECT_EQ(rule.check(LoopState{kAfter, 9, 9, 2.5, 0.3, 0.3}), std::nullopt);  // only before an iteration
}

TEST(StalledRule, JudgesTheBestZNotTheReferences) {
  // An annealing-like run: the reference wanders up and down while the best stays put.
  StalledRule rule(2.0, 0.1, 1e-4);
  for (double t = 0; t < 2.0; t += 0.125) {
    const double wander = 0.4 + 0.1 * std::sin(8 * t);
    ASSERT_EQ(rule.check(LoopState{kBefore, 0, 1, t, wander, 0.3}), std::nullopt);
  }
  EXPECT_EQ(rule.check(LoopState{kBefore, 0, 1, 2.0, 0.35, 0.3}), StopReason::Stalled);
}

TEST(StopRules, TheConvergenceRuleIsMadeOnlyForARunBoundByTime) {
  EXPECT_EQ(make_stop_rules(Budget{}).size(), 1u);  // off in a Budget made in code
  EXPECT_EQ(make_stop_rules(Budget{.converge = true}).size(), 2u);
  EXPECT_EQ(make_stop_rules(Budget{.max_seconds = 60, .converge = true}).size(), 3u);
  EXPECT_FALSE((Budget{.max_iterations = 100, .converge = true}.converge_applies()));
  EXPECT_EQ(make_stop_rules(Budget{.max_seconds = 60, .max_iterations = 100, .converge = true}).size(), 3u);
  EXPECT_EQ(make_stop_rules(Budget{.max_evaluations = 100, .converge = true}).size(), 2u);
  // At the cap and stalled at once: the cap is the reason.
  StopRules rules = make_stop_rules(Budget{.max_seconds = 2, .converge = true});
  EXPECT_EQ(rules.check(before(0, 0.3)), std::nullopt);
  EXPECT_EQ(rules.check(before(2, 0.3)), StopReason::TimeLimit);
}

// Every iteration takes 10 ms on the run's clock.
struct Tick final : Observer {
  explicit Tick(test::HandClock& c) : clock(c) {}
  Action on_iteration(const IterationRecord&, const Pattern&) override {
    clock.now += 0.01;
    return Action::Continue;
  }
  test::HandClock& clock;
};

Image guide() { return test::soft_guide(48, 48, 0.5, 0.2); }

LocalSearch small_search() {
  LocalSearch::Options o;
  o.candidates = 4;
  return LocalSearch(o);
}

TEST(StalledRule, EndsARealRunOnceItsBestStopsFalling) {
  LocalSearch s = small_search();
  test::HandClock clock(0.0);
  Tick tick(clock);
  const Budget b{.max_seconds = 600, .clock = &clock, .converge = true};
  const auto o = test::run_strategy(s, guide(), b, 5, {&tick});
  ASSERT_EQ(o.summary.reason, StopReason::Stalled);
  EXPECT_LT(o.summary.iterations, 60000);  // well before the 600 s cap
  // The rule only ends the run: up to there it is the run without it, bit for bit.
  test::HandClock free_clock(0.0);
  Tick free_tick(free_clock);
  const auto free = test::run_strategy(s, guide(), Budget{.max_iterations = o.summary.iterations}, 5, {&free_tick});
  EXPECT_TRUE(test::same_bits(free.log.z_reference, o.log.z_reference));
  // Its last window (2 s, or 10% of the elapsed time: 200 iterations or more) gained at most 1e-4
  // (two iterations into it: the sum of the 10 ms ticks is not exact).
  const auto& z = o.log.z_reference;
  const std::size_t n = z.size(), window = std::max<std::size_t>(200, static_cast<std::size_t>(0.1 * n));
  ASSERT_GT(n, window);
  EXPECT_LE(z[n - window + 1] - z[n - 1], 1e-4 * z[n - window + 1]);
  EXPECT_LT(z.back(), 0.9 * o.summary.z_initial);  // and it did descend first
}

TEST(StalledRule, NeverEndsARunGivenAnIterationCount) {
  LocalSearch s = small_search();
  test::HandClock clock(0.0);
  Tick tick(clock);
  const auto o =
      test::run_strategy(s, guide(), Budget{.max_iterations = 3000, .clock = &clock, .converge = true}, 5, {&tick});
  EXPECT_EQ(o.summary.reason, StopReason::IterationLimit);
  EXPECT_EQ(o.summary.iterations, 3000);
}

TEST(StalledRule, AStageThatStallsHandsOverToTheNext) {
  auto pipeline = make_pipeline(Json::parse(R"([{"type": "local_search", "candidates": 4, "max_seconds": 500},
      {"type": "random_search", "candidates": 4, "max_seconds": 500}])"),
                                "t.json", "/strategy");
  test::HandClock clock(0.0);
  Tick tick(clock);
  const auto o =
      test::run_strategy(*pipeline, guide(), Budget{.max_seconds = 600, .clock = &clock, .converge = true}, 5, {&tick});
  EXPECT_EQ(o.log.stage_starts, (std::vector<std::int32_t>{0, 1}));
  EXPECT_LT(clock.now, 500.0);  // the first stage ended by stalling, not at its own 500 s
  EXPECT_TRUE(o.summary.reason == StopReason::Stalled || o.summary.reason == StopReason::TimeLimit)
      << stop_reason_name(o.summary.reason);
}

}  // namespace
}  // namespace lp
