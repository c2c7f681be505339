// cell_heuristic: the paper's optimizer (Ji et al., Section 4.1).
//
// {"type": "cell_heuristic", ...} in the config's "strategy" block. Its options, their defaults, ranges and
// meanings: `lightplan options strategy/cell_heuristic` (docs/options.md), from the describe() in
// strategies/common/cell_proposer.h.
//
// Heuristics (R, the cells' g and the probabilities) are computed once per reference and reused
// until a candidate is accepted. Candidate k of iteration i draws every number from
// Stream(seed, i, k, Purpose::Propose), so results never depend on the thread count.
#include "strategies/cell_heuristic/cell_heuristic.h"

namespace lp {

Pattern CellHeuristic::random_start(const Pattern& frame, int shape_count, std::uint64_t seed) const {
  return lp::random_start(frame, options_.initial_count, options_.range(), shape_count, seed);
}

RunSummary CellHeuristic::run(const Problem& problem, Pattern& inout, const Budget& budget,
                              const Observers& observers) {
  if (inout.instances.empty()) inout = random_start(inout, static_cast<int>(problem.shapes.size()), problem.seed);
  CellHeuristicProposer proposer(options_, problem.objective, static_cast<int>(problem.shapes.size()), problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
