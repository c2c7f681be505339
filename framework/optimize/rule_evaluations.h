#pragma once
// Evaluation limit: no iteration begins once max_evaluations are done. An iteration evaluates K
// candidates, so a run may end up to K - 1 past the limit.
#include "framework/optimize/stop_rule.h"

namespace lp {

class EvaluationLimitRule final : public StopRule {
 public:
  explicit EvaluationLimitRule(std::int64_t max_evaluations) : max_(max_evaluations) {}
  std::optional<StopReason> check(const LoopState& s) override {
    if (s.point == StopPoint::BeforeIteration && s.evaluations >= max_) return StopReason::EvaluationLimit;
    return std::nullopt;
  }

 private:
  std::int64_t max_;
};

}  // namespace lp
