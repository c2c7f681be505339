#pragma once
// Simulated annealing over the shared loop: the best of K candidates is accepted by the Metropolis
// rule at a temperature that follows a schedule, so the reference may get worse; the run hands
// back the best pattern it saw. Moves are blind (random_search's) or the cell heuristics'.
// Options: `lightplan options strategy/simulated_annealing`.
#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "framework/core/json_reader.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/common/annealing.h"
#include "strategies/common/cell_proposer.h"
#include "strategies/common/random_proposer.h"

namespace lp {

class SimulatedAnnealing final : public Strategy {
 public:
  struct Options {
    enum class Moves { Random, CellHeuristic } moves = Moves::Random;
    AnnealingSchedule schedule;
    std::variant<RandomSearchOptions, CellHeuristicOptions> move_options = RandomSearchOptions{};

    int candidates() const;
    // Its own keys; every other key of the block is an option of the moves' strategy.
    template <class V>
    void describe(V& v) {
      v.choice("moves", moves, {{"random", Moves::Random}, {"cell_heuristic", Moves::CellHeuristic}},
               "how candidates are made: random_search's blind moves or the paper's cell heuristics");
      v.object("schedule", schedule, "the temperature, per iteration i counted from the end of the warm-up");
      v.rest("moves", {{"random", "strategy/random_search"}, {"cell_heuristic", "strategy/cell_heuristic"}});
    }
    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
  };

  explicit SimulatedAnnealing(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "simulated_annealing"; }
  int candidates() const override { return options_.candidates(); }
  std::vector<std::string> columns() const override { return {"temperature"}; }
  bool needs_residual() const override { return options_.moves == Options::Moves::CellHeuristic; }
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

}  // namespace lp
