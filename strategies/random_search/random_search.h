#pragma once
// The baseline the cell heuristics beat, after the paper's "straightforward stochastic
// optimization [that] might randomly adjust the transforms of each shape instance" (Section 4.1):
// every candidate randomly adjusts every instance and, beyond the paper's sentence, randomly adds
// or deletes instances, without looking at the picture. Same K candidates and greedy acceptance
// as the paper's loop (strategies/common/random_proposer.h, shared with simulated annealing).
// Options: `lightplan options strategy/random_search`.
#include <string>

#include "framework/optimize/strategy.h"
#include "strategies/common/random_proposer.h"

namespace lp {

class RandomSearch final : public Strategy {
 public:
  using Options = RandomSearchOptions;

  explicit RandomSearch(Options options) : options_(options) {}
  std::string name() const override { return "random_search"; }
  int candidates() const override { return options_.candidates; }
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

}  // namespace lp
