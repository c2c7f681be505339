#pragma once
// The paper's cell-heuristic optimizer (Section 4.1): candidates are made by creating instances
// in evaluation-lattice cells that need more light, deleting, shrinking or growing instances
// whose instance cells have too much or too little, and perturbing every instance a little
// (strategies/common/cell_proposer.h, shared with simulated annealing).
// Options: `lightplan options strategy/cell_heuristic`.
#include <cstdint>
#include <string>

#include "framework/optimize/strategy.h"
#include "strategies/common/cell_proposer.h"

namespace lp {

class CellHeuristic final : public Strategy {
 public:
  using Options = CellHeuristicOptions;

  explicit CellHeuristic(Options options) : options_(options) {}
  std::string name() const override { return "cell_heuristic"; }
  int candidates() const override { return options_.candidates; }
  bool needs_residual() const override { return true; }
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

  // A random starting pattern of options.initial_count instances (seeded, Purpose::InitialPattern).
  Pattern random_start(const Pattern& frame, int shape_count, std::uint64_t seed) const;

 private:
  Options options_;
};

}  // namespace lp
