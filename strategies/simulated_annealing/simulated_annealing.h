#pragma once
// Simulated annealing over the shared loop: the best of K candidates is accepted by the Metropolis
// rule at a temperature that follows a schedule, so the reference may get worse; the run hands
// back the best pattern it saw. Moves are blind (random_search's) or the cell heuristics'.
// Options and their defaults are documented at the top of simulated_annealing.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "framework/core/json_reader.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/common/cell_proposer.h"
#include "strategies/common/random_proposer.h"

namespace lp {

// exp(-delta / T) for delta > 0, 1 for delta <= 0, 0 for a worse move at T <= 0.
double metropolis_probability(double delta, double temperature);
// The acceptance rule: delta <= 0 always; else with probability exp(-delta / T), the uniform drawn
// from Stream(seed, iteration, 0, Purpose::Accept). T = 0 never accepts a worse move.
bool metropolis_accept(double delta, double temperature, std::uint64_t seed, std::int64_t iteration);

struct AnnealingSchedule {
  enum class Kind { Exponential, Linear } kind = Kind::Exponential;
  double t0 = 0.0;        // 0: estimate from the first moves
  double cooling = 0.995;  // exponential: T_i = t0 * cooling^i
  std::int64_t length = 10000;  // linear: T_i = t0 * max(0, 1 - i / length)
  int warmup = 20;              // iterations observed to estimate t0 (accepting greedily meanwhile)
  double initial_acceptance = 0.5;  // estimated t0 accepts the mean uphill move with this probability
  // T at iteration `i` counted from the end of the warm-up.
  double temperature(std::int64_t i) const;

  template <class V>
  void describe(V& v) {
    v.choice("type", kind, {{"exponential", Kind::Exponential}, {"linear", Kind::Linear}},
             "T_i = t0 x cooling^i, or T_i = t0 x max(0, 1 - i / length)");
    v.number("t0", t0, above(0), "starting temperature, in units of z",
             {.note = "leave it out to estimate it", .absent = "estimated over the warm-up: mean uphill delta / -ln(initial_acceptance)"});
    v.number("cooling", cooling, open_range(0, 1), "exponential: factor per iteration");
    v.integer("length", length, at_least(1), "linear: iterations until T reaches 0", {.unit = "iterations", .says_integer = false});
    v.integer("warmup", warmup, Range{1, 1'000'000}, "iterations observed to estimate t0 (accepting greedily meanwhile)",
              {.unit = "iterations"});
    v.number("initial_acceptance", initial_acceptance, open_range(0, 1),
             "probability that the estimated t0 accepts the mean uphill move");
  }
};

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
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

// Wraps a move proposer with the Metropolis rule and the schedule (public for tests).
class AnnealingProposer final : public Proposer {
 public:
  AnnealingProposer(Proposer& moves, const AnnealingSchedule& schedule, std::uint64_t seed)
      : moves_(moves), schedule_(schedule), seed_(seed), t0_(schedule.t0) {}
  void prepare(const Pattern& reference, double z) override { moves_.prepare(reference, z); }
  void propose(const Pattern& reference, std::int64_t iteration, int k, Pattern& out) const override {
    moves_.propose(reference, iteration, k, out);
  }
  bool accept(double z_best, double z_reference, std::int64_t iteration) override;
  void fill_columns(std::int64_t, std::span<double> out) const override { out[0] = temperature_; }
  double t0() const { return t0_; }  // 0 until estimated

 private:
  Proposer& moves_;
  AnnealingSchedule schedule_;
  std::uint64_t seed_;
  double t0_;
  std::int64_t start_ = 0;  // iteration the schedule starts at (after the warm-up)
  double uphill_sum_ = 0.0;
  std::int64_t uphill_count_ = 0;
  double temperature_ = 0.0;  // of the last accept(); NaN during the warm-up
};

}  // namespace lp
