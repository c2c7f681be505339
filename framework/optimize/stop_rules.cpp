#include "framework/optimize/stop_rules.h"

#include "framework/optimize/rule_converged.h"
#include "framework/optimize/rule_evaluations.h"
#include "framework/optimize/rule_interrupt.h"
#include "framework/optimize/rule_iterations.h"
#include "framework/optimize/rule_stalled.h"
#include "framework/optimize/rule_time.h"

namespace lp {

std::optional<StopReason> StopRules::check(const LoopState& state) {
  for (auto& r : rules_)
    if (auto why = r->check(state)) return why;
  return std::nullopt;
}

// The order is the precedence when several fire at once (the run file records the first).
StopRules make_stop_rules(const Budget& b) {
  StopRules rules;
  rules.add(std::make_unique<ConvergedRule>(b.z0));
  if (b.interrupt) rules.add(std::make_unique<InterruptRule>(*b.interrupt));
  if (b.max_iterations > 0) rules.add(std::make_unique<IterationLimitRule>(b.max_iterations));
  if (b.max_evaluations > 0) rules.add(std::make_unique<EvaluationLimitRule>(b.max_evaluations));
  if (b.max_seconds > 0) rules.add(std::make_unique<TimeLimitRule>(b.max_seconds));
  // After the time limit: a run at its cap that has also stalled ended by its cap.
  if (b.converge_applies())
    rules.add(std::make_unique<StalledRule>(b.converge_window_s, b.converge_fraction, b.converge_threshold));
  return rules;
}

}  // namespace lp
