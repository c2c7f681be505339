#pragma once
// Strategies run one after another on the same pattern, recorded as one run: "strategy" given
// as a list, [{"type": "cell_heuristic", "max_seconds": 20}, {"type": "ceres_refine"}]. Each
// stage starts from the best pattern of the one before; /iterations continues across stages
// (its `stage` column says whose row it is) and the root "stop" budget bounds the whole run.
// A single strategy block is a pipeline of one stage, so every run file has the same layout.
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"
#include "framework/optimize/strategy.h"

namespace lp {

class Pipeline final : public Strategy {
 public:
  struct Stage {
    std::unique_ptr<Strategy> strategy;
    Budget budget;             // its own limits (kLimitKeys; 0 = none), capped by what the root budget has left
    std::string options_json;  // the stage's block as given
  };
  explicit Pipeline(std::vector<Stage> stages);

  std::string name() const override;  // the stages' names joined by "+"
  int candidates() const override;    // the widest stage's K
  std::vector<std::string> columns() const override { return columns_; }
  bool needs_residual() const override;
  RunLayout layout() const;
  std::size_t size() const { return stages_.size(); }
  Strategy& stage(std::size_t k) { return *stages_[k].strategy; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  std::vector<Stage> stages_;
  std::vector<std::string> columns_;  // union of the stages' columns, in order of first appearance
};

// The stage budget keys (kLimitKeys) of a strategy block, read and removed; InputErrors name the field.
Budget read_stage_budget(Json& block, const std::string& source, const std::string& pointer);
// Their listing, "strategy/budget": keys every strategy block takes.
std::vector<SectionSpec> stage_budget_sections();

}  // namespace lp
