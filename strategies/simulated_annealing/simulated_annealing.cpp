// simulated_annealing: Metropolis acceptance over the shared K-candidate loop.
//
// {"type": "simulated_annealing", ...} in the config's "strategy" block. Its options, their defaults, ranges and
// meanings: `lightplan options strategy/simulated_annealing` (docs/options.md), from the describe() in
// simulated_annealing.h.
//
// Acceptance of the best candidate: delta <= 0 always, else with probability exp(-delta / T),
// from a uniform of Stream(seed, iteration, 0, Purpose::Accept). The reference may get worse;
// the loop keeps the best pattern seen and hands that back. /iterations/temperature records T
// (NaN during the warm-up).
#include "strategies/simulated_annealing/simulated_annealing.h"

#include "framework/core/option_reader.h"
#include "strategies/common/options.h"

namespace lp {

int SimulatedAnnealing::Options::candidates() const {
  return std::visit([](const auto& o) { return o.candidates; }, move_options);
}

SimulatedAnnealing::Options SimulatedAnnealing::Options::from_json(const Json& block, const std::string& source,
                                                                   const std::string& pointer) {
  Options o;
  OptionReader r(block, source, pointer);
  o.describe(r);
  const Json rest = without_keys(block, {"moves", "schedule"});
  if (o.moves == Moves::Random) o.move_options = RandomSearchOptions::from_json(rest, source, pointer);
  else o.move_options = CellHeuristicOptions::from_json(rest, source, pointer);
  return o;
}

RunSummary SimulatedAnnealing::run(const Problem& problem, Pattern& inout, const Budget& budget,
                                   const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  std::unique_ptr<Proposer> moves;
  if (const auto* c = std::get_if<CellHeuristicOptions>(&options_.move_options)) {
    if (inout.instances.empty()) inout = random_start(inout, c->initial_count, c->range(), shape_count, problem.seed);
    moves = std::make_unique<CellHeuristicProposer>(*c, problem.objective, shape_count, problem.seed);
  } else {
    const auto& rs = std::get<RandomSearchOptions>(options_.move_options);
    if (inout.instances.empty()) inout = random_start(inout, rs.initial_count, rs.range(), shape_count, problem.seed);
    moves = std::make_unique<RandomProposer>(rs, shape_count, problem.seed);
  }
  AnnealingProposer proposer(*moves, options_.schedule, problem.seed);
  LoopSettings settings{name(), options_.candidates(), problem.seed, 1};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
