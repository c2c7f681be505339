#pragma once
// The blind candidate generator and its options, shared by the random_search strategy and
// simulated_annealing's "random" moves: every candidate randomly adjusts every instance and
// randomly adds or deletes instances, without looking at the picture. The options, declared below,
// are listed by `lightplan options strategy/random_search`.
#include <cstdint>
#include <string>

#include "framework/core/json_reader.h"
#include "framework/optimize/stochastic_loop.h"
#include "strategies/common/move_options.h"
#include "strategies/common/moves.h"

namespace lp {

// The shared move options (initial_count, max_instances, scales, perturbation) plus these.
struct RandomSearchOptions : MoveOptions {
  int candidates = 12;
  double delete_probability = 0.01;
  double create_rate = 1.0;

  template <class V>
  void describe(V& v) {
    v.integer("candidates", candidates, Range{1, 4096}, "K, candidates per iteration (as the cell heuristic)");
    MoveOptions::describe(v);
    v.number("delete_probability", delete_probability, Range{0, 1}, "chance that a candidate drops each instance");
    v.number("create_rate", create_rate, Range{0, 1000},
             "expected new instances per candidate, placed uniformly: floor(rate), plus one with probability rate - "
             "floor(rate)");
  }

  // Reads `block`, rejects unknown keys, then validate()s (MoveOptions' rules between keys).
  static RandomSearchOptions from_json(const Json& block, const std::string& source, const std::string& pointer);
};

// Blind moves, public for the annealing strategy and for tests.
class RandomProposer final : public Proposer {
 public:
  RandomProposer(const RandomSearchOptions& options, int shape_count, std::uint64_t seed);
  void prepare(const Pattern&, double, const ReferenceState*) override {}
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override;

 private:
  const RandomSearchOptions& o_;
  NewInstanceRange range_;
  Perturbation perturbation_;
  int shape_count_;
  std::uint64_t seed_;
};

}  // namespace lp
