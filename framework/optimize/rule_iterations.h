#pragma once
// Iteration limit: no iteration begins once max_iterations are done.
#include "framework/optimize/stop_rule.h"

namespace lp {

class IterationLimitRule final : public StopRule {
 public:
  explicit IterationLimitRule(std::int64_t max_iterations) : max_(max_iterations) {}
  std::optional<StopReason> check(const LoopState& s) override {
    if (s.point == StopPoint::BeforeIteration && s.iterations >= max_) return StopReason::IterationLimit;
    return std::nullopt;
  }

 private:
  std::int64_t max_;
};

}  // namespace lp
