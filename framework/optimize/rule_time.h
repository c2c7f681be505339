#pragma once
// Time limit: no iteration begins once max_seconds have passed on the budget's clock (a paused
// clock's pauses excluded: LoopState::seconds is read from it).
#include "framework/optimize/stop_rule.h"

namespace lp {

class TimeLimitRule final : public StopRule {
 public:
  explicit TimeLimitRule(double max_seconds) : max_(max_seconds) {}
  std::optional<StopReason> check(const LoopState& s) override {
    if (s.point == StopPoint::BeforeIteration && s.seconds >= max_) return StopReason::TimeLimit;
    return std::nullopt;
  }

 private:
  double max_;
};

}  // namespace lp
