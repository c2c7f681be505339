#pragma once
// The paper's candidate generator (Section 4.1) and its options, shared by the cell_heuristic
// strategy and simulated_annealing's "cell_heuristic" moves: create instances in evaluation-
// lattice cells that need more light, delete, shrink or grow instances whose instance cells have
// too much or too little, and perturb every instance a little. The options, declared below,
// are listed by `lightplan options strategy/cell_heuristic`.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/rng.h"
#include "framework/objective/difference_map.h"
#include "framework/optimize/stochastic_loop.h"
#include "strategies/common/move_options.h"
#include "strategies/common/moves.h"

namespace lp {

// The paper's probabilities; 0 outside the range where the rule applies.
// p_cre = (g - lambda_cre) / (1 - lambda_cre) for g > lambda_cre.
double create_probability(double g, double lambda_cre);
// p_del = (g - lambda_del) / (-1 - lambda_del) for g < lambda_del.
double delete_probability(double g, double lambda_del);

// The shared move options (initial_count, max_instances, scales, perturbation) plus these.
struct CellHeuristicOptions : MoveOptions {
  int candidates = 12;
  int cell_size = 32;
  double instance_cell_factor = 1.0;
  // Ranked over the whole run, 300 iterations to an idle 5 s, on every bundled guide under both
  // objectives (scripts/lambda_whole_run.sh, benchmarks/RESULTS.md): a low lambda_cre fills thin and
  // light strokes (a 32 px cell a thin stroke crosses has g far below 0.3); lambda_inc 0.05 with
  // lambda_del -0.3 came first on the grey guides under density, 6-10% ahead of 0.01 with -0.1.
  double lambda_cre = 0.1, lambda_inc = 0.05, lambda_rec = -0.05, lambda_del = -0.3;

  template <class V>
  void describe(V& v) {
    v.integer("candidates", candidates, Range{1, 4096}, "K, candidates per iteration (the paper's Figure 5 uses 12)");
    v.integer("cell_size", cell_size, Range{1, 1 << 16}, "side of the evaluation lattice's square cells",
              {.unit = "pixels"});
    v.number("instance_cell_factor", instance_cell_factor, above(0), "an instance cell's side = scale x this");
    v.number("lambda_cre", lambda_cre, any_value(),
             "create where a lattice cell has g > lambda_cre (lambda_inc <= lambda_cre < 1)");
    v.number("lambda_inc", lambda_inc, any_value(), "grow an instance whose cell has g > lambda_inc (0 <= lambda_inc)");
    v.number("lambda_rec", lambda_rec, any_value(),
             "shrink an instance whose cell has g < lambda_rec (lambda_rec <= 0)");
    v.number("lambda_del", lambda_del, any_value(),
             "delete where an instance cell has g < lambda_del (-1 < lambda_del <= lambda_rec)");
    MoveOptions::describe(v);
  }
  // Reads `block` (found at `pointer` in `source`), rejects unknown keys, then validate()s.
  static CellHeuristicOptions from_json(const Json& block, const std::string& source, const std::string& pointer);
  // The rules between keys: "<source>: /strategy/lambda_del = 0.3: must satisfy ...".
  void validate(const std::string& source, const std::string& pointer) const;
};

// The candidate generator, public so tests can check the rules on hand-made guides.
class CellHeuristicProposer final : public Proposer {
 public:
  // `objective` must have a difference image (has_residual()): the heuristics read R from it.
  CellHeuristicProposer(const CellHeuristicOptions& options, const Objective& objective, int shape_count,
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
  const CellHeuristicOptions& o_;
  Perturbation perturbation_;
  const Objective& objective_;
  std::unique_ptr<ObjectiveScratch> scratch_;  // for the cell indices, computed serially in prepare()
  int shape_count_;
  std::uint64_t seed_;
  CellIndices cells_;
  std::vector<double> p_delete_;      // per reference instance
  std::vector<Creatable> creatable_;  // lattice cells with g > lambda_cre
};

}  // namespace lp
