// The budget and its stop rules on hand-made states: each rule at both points of the loop, the
// order they are made in, the pausable clock on a hand-driven time, and the remainder a
// pipeline stage gets of the root budget.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "framework/optimize/budget.h"
#include "framework/optimize/pausable_clock.h"
#include "framework/optimize/rule_converged.h"
#include "framework/optimize/rule_evaluations.h"
#include "framework/optimize/rule_interrupt.h"
#include "framework/optimize/rule_iterations.h"
#include "framework/optimize/rule_time.h"
#include "framework/optimize/stop_rules.h"
#include "tests/support/hand_clock.h"

namespace lp {
namespace {

constexpr StopPoint kBefore = StopPoint::BeforeIteration, kAfter = StopPoint::AfterIteration;

LoopState at(StopPoint p, std::int64_t iterations, std::int64_t evaluations, double seconds, double z) {
  return LoopState{p, iterations, evaluations, seconds, z, z};
}

TEST(StopRule, ConvergedAtZ0AtBothPoints) {
  ConvergedRule rule(0.25);
  EXPECT_EQ(rule.check(at(kBefore, 0, 1, 0, 0.25)), StopReason::Converged);
  EXPECT_EQ(rule.check(at(kAfter, 7, 85, 3, 0.2)), StopReason::Converged);
  EXPECT_EQ(rule.check(at(kAfter, 7, 85, 3, 0.2500001)), std::nullopt);
  ConvergedRule perfect(0.0);  // z0 = 0: only an exact match
  EXPECT_EQ(perfect.check(at(kAfter, 1, 13, 0, 1e-12)), std::nullopt);
  EXPECT_EQ(perfect.check(at(kAfter, 1, 13, 0, 0.0)), StopReason::Converged);
}

TEST(StopRule, InterruptOnlyBeforeAnIteration) {
  std::atomic<bool> flag{false};
  InterruptRule rule(flag);
  EXPECT_EQ(rule.check(at(kBefore, 3, 37, 1, 0.5)), std::nullopt);
  flag = true;
  EXPECT_EQ(rule.check(at(kBefore, 3, 37, 1, 0.5)), StopReason::Interrupted);
  EXPECT_EQ(rule.check(at(kAfter, 3, 37, 1, 0.5)), std::nullopt);
}

TEST(StopRule, CountLimitsFireWhenReachedBeforeAnIteration) {
  IterationLimitRule iterations(5);
  EXPECT_EQ(iterations.check(at(kBefore, 4, 1000, 99, 0.5)), std::nullopt);
  EXPECT_EQ(iterations.check(at(kBefore, 5, 0, 0, 0.5)), StopReason::IterationLimit);
  EXPECT_EQ(iterations.check(at(kAfter, 5, 0, 0, 0.5)), std::nullopt);
  EvaluationLimitRule evaluations(100);
  EXPECT_EQ(evaluations.check(at(kBefore, 99, 99, 99, 0.5)), std::nullopt);
  EXPECT_EQ(evaluations.check(at(kBefore, 0, 100, 0, 0.5)), StopReason::EvaluationLimit);
  EXPECT_EQ(evaluations.check(at(kBefore, 0, 109, 0, 0.5)), StopReason::EvaluationLimit);  // K past it
  EXPECT_EQ(evaluations.check(at(kAfter, 0, 109, 0, 0.5)), std::nullopt);
}

TEST(StopRule, TimeLimitReadsTheStatesSeconds) {
  TimeLimitRule rule(2.0);
  EXPECT_EQ(rule.check(at(kBefore, 1000, 1000, 1.999, 0.5)), std::nullopt);
  EXPECT_EQ(rule.check(at(kBefore, 0, 1, 2.0, 0.5)), StopReason::TimeLimit);
  EXPECT_EQ(rule.check(at(kAfter, 0, 1, 2.5, 0.5)), std::nullopt);
}

TEST(StopRules, MadeFromTheBudgetInTheOrderOfPrecedence) {
  EXPECT_EQ(make_stop_rules(Budget{}).size(), 1u);  // converged (z0 = 0) always
  std::atomic<bool> flag{true};
  const Budget b{.z0 = 0.1, .max_seconds = 2, .max_iterations = 5, .max_evaluations = 50, .interrupt = &flag};
  StopRules rules = make_stop_rules(b);
  EXPECT_EQ(rules.size(), 5u);
  EXPECT_EQ(rules.check(at(kBefore, 5, 50, 2, 0.1)), StopReason::Converged);
  EXPECT_EQ(rules.check(at(kBefore, 5, 50, 2, 0.2)), StopReason::Interrupted);
  EXPECT_EQ(rules.check(at(kAfter, 5, 50, 2, 0.2)), std::nullopt);  // only z0 is asked after
  flag = false;
  EXPECT_EQ(rules.check(at(kBefore, 5, 50, 2, 0.2)), StopReason::IterationLimit);
  EXPECT_EQ(rules.check(at(kBefore, 4, 50, 2, 0.2)), StopReason::EvaluationLimit);
  EXPECT_EQ(rules.check(at(kBefore, 4, 49, 2, 0.2)), StopReason::TimeLimit);
  EXPECT_EQ(rules.check(at(kBefore, 4, 49, 1.9, 0.2)), std::nullopt);
}

TEST(PausableClock, APausedIntervalIsNotCounted) {
  test::HandClock source(10.0);
  PausableClock clock(source);
  EXPECT_EQ(clock.seconds(), 10.0);
  source.now = 12.0;
  clock.pause();
  clock.pause();  // a second pause changes nothing
  EXPECT_TRUE(clock.paused());
  source.now = 20.0;
  EXPECT_EQ(clock.seconds(), 12.0);
  clock.resume();
  EXPECT_FALSE(clock.paused());
  source.now = 23.0;
  EXPECT_EQ(clock.seconds(), 15.0);
  clock.resume();  // resuming a running clock changes nothing
  clock.pause();
  source.now = 30.0;
  clock.resume();
  source.now = 31.0;
  EXPECT_EQ(clock.seconds(), 16.0);  // 10 + 2 + 3 + 1: two pauses left out
}

TEST(PausableClock, OnTheSteadyClockStandsStillWhilePaused) {
  PausableClock clock;
  clock.pause();
  const double t = clock.seconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(clock.seconds(), t);
  clock.resume();
  EXPECT_LT(clock.seconds() - t, 0.025);  // the 30 ms were not counted
  EXPECT_GE(clock.seconds(), t);
}

TEST(BudgetForPart, TheRootCapsAStageWithWhatIsLeft) {
  std::atomic<bool> flag{false};
  test::HandClock clock(0.0);
  const Budget whole{.z0 = 0.05, .max_seconds = 60, .max_iterations = 100, .interrupt = &flag, .clock = &clock};
  const auto p = budget_for_part(whole, Budget{.max_iterations = 30}, BudgetUse{10.0, 20, 240});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->max_seconds, 50.0);   // none of its own: what is left
  EXPECT_EQ(p->max_iterations, 30);  // its own, tighter than the 80 left
  EXPECT_EQ(p->max_evaluations, 0);  // no limit anywhere
  EXPECT_EQ(p->z0, 0.05);
  EXPECT_EQ(p->interrupt, &flag);
  EXPECT_EQ(p->clock, &clock);
  const auto q = budget_for_part(whole, Budget{.max_seconds = 5, .max_iterations = 90}, BudgetUse{58.5, 20, 240});
  ASSERT_TRUE(q);
  EXPECT_EQ(q->max_seconds, 1.5);  // what is left, tighter than its own 5
  EXPECT_EQ(q->max_iterations, 80);
  // No root limits: the stage's own.
  const auto r = budget_for_part(Budget{}, Budget{.max_seconds = 3, .max_evaluations = 7}, BudgetUse{1e6, 1000, 1000});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->max_seconds, 3.0);
  EXPECT_EQ(r->max_iterations, 0);
  EXPECT_EQ(r->max_evaluations, 7);
}

TEST(BudgetForPart, NoPartRunsOnceARootLimitIsUsedUp) {
  const Budget whole{.max_seconds = 60, .max_iterations = 100, .max_evaluations = 1200};
  EXPECT_FALSE(budget_for_part(whole, Budget{}, BudgetUse{60.0, 0, 0}));
  EXPECT_FALSE(budget_for_part(whole, Budget{}, BudgetUse{0.0, 100, 0}));
  EXPECT_FALSE(budget_for_part(whole, Budget{}, BudgetUse{0.0, 0, 1211}));  // K past the limit
  // A stage with limits of its own does not outlive the root's either.
  EXPECT_FALSE(budget_for_part(whole, Budget{.max_seconds = 10, .max_iterations = 10}, BudgetUse{61.0, 5, 60}));
  EXPECT_FALSE(budget_for_part(whole, Budget{.max_iterations = 10}, BudgetUse{1.0, 100, 60}));
  EXPECT_TRUE(budget_for_part(whole, Budget{.max_iterations = 10}, BudgetUse{59.9, 99, 1199}));
}

TEST(Budget, LimitsGivenAndTheDefaultClock) {
  EXPECT_FALSE(Budget{.z0 = 0.5}.limits_given());
  EXPECT_TRUE(Budget{.max_evaluations = 1}.limits_given());
  EXPECT_EQ(&Budget{}.run_clock(), &steady_run_clock());
  test::HandClock c(3.0);
  EXPECT_EQ(Budget{.clock = &c}.run_clock().seconds(), 3.0);
}

}  // namespace
}  // namespace lp
