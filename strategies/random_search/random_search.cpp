// random_search: a baseline after the paper's one sentence on it (Ji et al., Section 4.1): "A
// straightforward stochastic optimization might randomly adjust the transforms of each shape
// instance." The paper says no more about it. This baseline also creates and deletes instances
// (create_rate, delete_probability below), since a pattern of a fixed count could not follow the
// guide at all; it uses none of the cell heuristics and accepts a candidate as the paper's loop
// does.
//
// {"type": "random_search", ...} in the config's "strategy" block. Every option, its default and
// its meaning (sizes in render pixels, angles in degrees). The options are declared in
// strategies/common/random_proposer.h; `lightplan options strategy/random_search` lists them from
// there, and tests/option_docs_test.cpp holds this table to that list:
//
//   candidates            12     K, candidates per iteration (as the cell heuristic)
//   initial_count         20     instances of the random starting pattern
//   max_instances         5000   no creation beyond this many instances
//   scale_min             8      range of a new instance's scale, and the clamp for all scales
//   scale_max             40
//   scale_step            0.1    every instance's scale is multiplied by 1 + scale_step x U[-1, 1)
//                                (the cell heuristic picks the sign from the cell; this cannot)
//   offset_sigma          1.0    per-candidate perturbation of every centre (normal, pixels)
//   rotation_sigma        3.0    ... of every rotation about z (normal, degrees)
//   tilt_sigma            1.0    ... of every rotation about x and y (normal, degrees)
//   tilt_max              30     rotations about x and y stay within [-tilt_max, tilt_max]
//   perturb_probability   1.0    chance that an instance is perturbed in a candidate
//   delete_probability    0.01   chance that a candidate drops each instance
//   create_rate           1.0    expected new instances per candidate, placed uniformly over
//                                the frame: floor(rate) of them, plus one with probability
//                                rate - floor(rate)
//
// Acceptance is the paper's: the best candidate replaces the reference if strictly better.
// Candidate k of iteration i draws every number from Stream(seed, i, k, Purpose::Propose).
#include "strategies/random_search/random_search.h"

namespace lp {

RunSummary RandomSearch::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  if (inout.instances.empty()) inout = random_start(inout, options_.initial_count, options_.range(), shape_count, problem.seed);
  RandomProposer proposer(options_, shape_count, problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
