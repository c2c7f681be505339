#pragma once
// The paper's "straightforward stochastic optimization", the baseline the cell heuristics beat:
// every candidate randomly adjusts every instance and randomly adds or deletes instances, without
// looking at the picture. Same K candidates and greedy acceptance as the paper's loop.
// Options and their defaults are documented at the top of random_search.cpp.
#include <cstdint>
#include <string>

#include "framework/core/json_reader.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/common/move_options.h"
#include "strategies/common/moves.h"

namespace lp {

class RandomSearch final : public Strategy {
 public:
  // The shared move options (initial_count, max_instances, scales, perturbation) plus these.
  struct Options : MoveOptions {
    int candidates = 12;
    double delete_probability = 0.01;
    double create_rate = 1.0;

    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
    void validate(const std::string& source, const std::string& pointer) const;
  };

  explicit RandomSearch(Options options) : options_(options) {}
  std::string name() const override { return "random_search"; }
  int candidates() const override { return options_.candidates; }
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

// Blind moves, public for the annealing strategy and for tests.
class RandomProposer final : public Proposer {
 public:
  RandomProposer(const RandomSearch::Options& options, int shape_count, std::uint64_t seed);
  void prepare(const Pattern&, double, const ReferenceState*) override {}
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override;

 private:
  const RandomSearch::Options& o_;
  NewInstanceRange range_;
  Perturbation perturbation_;
  int shape_count_;
  std::uint64_t seed_;
};

}  // namespace lp
