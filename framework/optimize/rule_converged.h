#pragma once
// Converged: the reference is good enough (the paper's z <= z0). Asked at both points, so a
// starting pattern that already meets z0 runs no iteration.
#include "framework/optimize/stop_rule.h"

namespace lp {

class ConvergedRule final : public StopRule {
 public:
  explicit ConvergedRule(double z0) : z0_(z0) {}
  std::optional<StopReason> check(const LoopState& s) override {
    if (s.z_reference <= z0_) return StopReason::Converged;
    return std::nullopt;
  }

 private:
  double z0_;
};

}  // namespace lp
