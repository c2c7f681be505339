// cell_heuristic: the paper's optimizer (Ji et al., Section 4.1).
//
// {"type": "cell_heuristic", ...} in the config's "strategy" block. Every option, its default
// and its meaning (sizes in render pixels, angles in degrees). The options are declared in
// strategies/common/cell_proposer.h; `lightplan options strategy/cell_heuristic` lists them from
// there, and tests/option_docs_test.cpp holds this table to that list:
//
//   candidates            12     K, candidates per iteration (the paper's Figure 5 uses 12)
//   cell_size             32     side of the evaluation lattice's square cells
//   instance_cell_factor  1.0    an instance cell's side = scale x this
//   lambda_cre            0.1    create where a lattice cell has g > lambda_cre, with
//                                p_cre = (g - lambda_cre) / (1 - lambda_cre)
//   lambda_inc            0.01   grow an instance whose cell has g > lambda_inc
//   lambda_rec           -0.05   shrink an instance whose cell has g < lambda_rec
//   lambda_del           -0.1    delete where an instance cell has g < lambda_del, with
//                                p_del = (g - lambda_del) / (-1 - lambda_del)
//                                (-1 < lambda_del <= lambda_rec <= 0 <= lambda_inc <= lambda_cre < 1;
//                                the four defaults are the λ ablation's best over the bundled
//                                guides, benchmarks/RESULTS.md; the paper gives no values)
//   initial_count         20     instances of the random starting pattern
//   max_instances         5000   no creation beyond this many instances
//   scale_min             8      range of a new instance's scale, and the clamp for all scales
//   scale_max             40
//   scale_step            0.1    grow/shrink multiplies the scale by 1 +/- scale_step x U[0, 1)
//   offset_sigma          1.0    per-candidate perturbation of every centre (normal, pixels)
//   rotation_sigma        3.0    ... of every rotation about z (normal, degrees)
//   tilt_sigma            1.0    ... of every rotation about x and y (normal, degrees)
//   tilt_max              30     rotations about x and y stay within [-tilt_max, tilt_max];
//                                new instances draw them uniformly there (0: flat shapes)
//   perturb_probability   1.0    chance that an instance is perturbed in a candidate (the
//                                paper perturbs every instance: 1)
//
// Heuristics (R, the cells' g and the probabilities) are computed once per reference and reused
// until a candidate is accepted. Candidate k of iteration i draws every number from
// Stream(seed, i, k, Purpose::Propose), so results never depend on the thread count.
#include "strategies/cell_heuristic/cell_heuristic.h"

namespace lp {

Pattern CellHeuristic::random_start(const Pattern& frame, int shape_count, std::uint64_t seed) const {
  return lp::random_start(frame, options_.initial_count, options_.range(), shape_count, seed);
}

RunSummary CellHeuristic::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  if (inout.instances.empty()) inout = random_start(inout, static_cast<int>(problem.shapes.size()), problem.seed);
  CellHeuristicProposer proposer(options_, problem.objective, static_cast<int>(problem.shapes.size()), problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
