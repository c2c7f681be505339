#pragma once
// Interrupted: the artist's stop (stop.h: SIGINT/SIGTERM set the flag), seen before an iteration
// begins, so the one running finishes and the run ends cleanly.
#include <atomic>

#include "framework/optimize/stop_rule.h"

namespace lp {

class InterruptRule final : public StopRule {
 public:
  explicit InterruptRule(const std::atomic<bool>& flag) : flag_(flag) {}
  std::optional<StopReason> check(const LoopState& s) override {
    if (s.point == StopPoint::BeforeIteration && flag_.load(std::memory_order_relaxed)) return StopReason::Interrupted;
    return std::nullopt;
  }

 private:
  const std::atomic<bool>& flag_;
};

}  // namespace lp
