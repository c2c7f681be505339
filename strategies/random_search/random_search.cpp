// random_search: a baseline after the paper's one sentence on it (Ji et al., Section 4.1): "A
// straightforward stochastic optimization might randomly adjust the transforms of each shape
// instance." The paper says no more about it. This baseline also creates and deletes instances
// (create_rate, delete_probability below), since a pattern of a fixed count could not follow the
// guide at all; it uses none of the cell heuristics and accepts a candidate as the paper's loop
// does.
//
// {"type": "random_search", ...} in the config's "strategy" block. Its options, their defaults, ranges and
// meanings: `lightplan options strategy/random_search` (docs/options.md), from the describe() in
// strategies/common/random_proposer.h.
//
// Acceptance is the paper's: the best candidate replaces the reference if strictly better.
// Candidate k of iteration i draws every number from Stream(seed, i, k, Purpose::Propose).
#include "strategies/random_search/random_search.h"

namespace lp {

RunSummary RandomSearch::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  if (inout.instances.empty())
    inout = random_start(inout, options_.initial_count, options_.range(), shape_count, problem.seed);
  RandomProposer proposer(options_, shape_count, problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
