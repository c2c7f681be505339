#pragma once
// The paper's cell-heuristic optimizer (Section 4.1): candidates are made by creating instances
// in evaluation-lattice cells that need more light, deleting, shrinking or growing instances
// whose instance cells have too much or too little, and perturbing every instance a little.
// Options and their defaults are documented at the top of cell_heuristic.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/rng.h"
#include "framework/objective/difference_map.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/common/move_options.h"
#include "strategies/common/moves.h"

namespace lp {

// The paper's probabilities; 0 outside the range where the rule applies.
// p_cre = (g - lambda_cre) / (1 - lambda_cre) for g > lambda_cre.
double create_probability(double g, double lambda_cre);
// p_del = (g - lambda_del) / (-1 - lambda_del) for g < lambda_del.
double delete_probability(double g, double lambda_del);

class CellHeuristic final : public Strategy {
 public:
  // The shared move options (initial_count, max_instances, scales, perturbation) plus these.
  struct Options : MoveOptions {
    int candidates = 12;
    int cell_size = 32;
    double instance_cell_factor = 1.0;
    double lambda_cre = 0.3, lambda_inc = 0.05, lambda_rec = -0.05, lambda_del = -0.3;

    // Reads `block` (found at `pointer` in `source`), rejects unknown keys, then validate()s.
    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
    // InputError naming the field: "<source>: /strategy/lambda_del = 0.3: must satisfy ...".
    void validate(const std::string& source, const std::string& pointer) const;
  };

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

// The candidate generator, public so tests can check the rules on hand-made guides.
class CellHeuristicProposer final : public Proposer {
 public:
  // `objective` must have a difference image (has_residual()): the heuristics read R from it.
  CellHeuristicProposer(const CellHeuristic::Options& options, const Objective& objective, int shape_count,
                        std::uint64_t seed);
  void prepare(const Pattern& reference, double z_reference, const ReferenceState* state) override;
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override;

  const CellIndices& cells() const { return cells_; }
  // A new instance inside [x0, x1) x [y0, y1), random rotation, scale and shape.
  Instance random_instance(Stream& rng, double x0, double y0, double x1, double y1) const;

 private:
  struct Creatable {
    double x0, y0, x1, y1, p;
  };
  const CellHeuristic::Options& o_;
  Perturbation perturbation_;
  const Objective& objective_;
  std::unique_ptr<ObjectiveScratch> scratch_;  // for the cell indices, computed serially in prepare()
  int shape_count_;
  std::uint64_t seed_;
  CellIndices cells_;
  std::vector<double> p_delete_;     // per reference instance
  std::vector<Creatable> creatable_;  // lattice cells with g > lambda_cre
};

}  // namespace lp
