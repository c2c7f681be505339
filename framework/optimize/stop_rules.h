#pragma once
// The stop rules of one run, made from its budget and asked in order (stop_rule.h has the contract).
#include <memory>
#include <optional>
#include <vector>

#include "framework/optimize/budget.h"
#include "framework/optimize/stop_rule.h"

namespace lp {

class StopRules {
 public:
  void add(std::unique_ptr<StopRule> rule) { rules_.push_back(std::move(rule)); }
  // The first rule's reason to stop, asked in the order added.
  std::optional<StopReason> check(const LoopState& state);
  std::size_t size() const { return rules_.size(); }

 private:
  std::vector<std::unique_ptr<StopRule>> rules_;
};

StopRules make_stop_rules(const Budget& budget);

}  // namespace lp
