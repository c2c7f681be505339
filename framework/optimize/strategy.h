#pragma once
// A search method: made by name from its JSON block ({"type": "cell_heuristic", ...}, see
// strategies/registry.h), it improves a pattern within a budget and reports what happened.
#include <cstdint>
#include <string>
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/optimize/budget.h"
#include "framework/optimize/observer.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

// What a strategy works on. The objective is all most strategies need (the cell heuristics read
// R through it); the guide and shapes are there for strategies that model the picture themselves
// (ceres_refine's smooth surrogate).
struct Problem {
  const Objective& objective;
  const Image& guide;      // 1 channel at the render size
  const ShapeSet& shapes;  // indexed by Instance::shape
  std::uint64_t seed = 1;
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // Candidates generated per iteration (the width of the HDF5 z_candidates table).
  virtual int candidates() const = 0;
  // True for a strategy that ends by itself (a local refinement): a pipeline stage running it
  // needs no budget of its own.
  virtual bool finishes_by_itself() const { return false; }
  // True if it reads the objective's difference image R (Objective::has_residual()): the cell
  // heuristics. check_objective() refuses an objective without one before the run starts.
  virtual bool needs_residual() const { return false; }
  // Extra per-iteration columns it fills in IterationRecord::columns (e.g. "temperature").
  virtual std::vector<std::string> columns() const { return {}; }
  // Tables beyond /iterations it reports through Observer::on_log, as stage 0.
  virtual std::vector<LogSpec> logs() const { return {}; }
  // `inout` holds the starting pattern (width, height and shapes set; no instances means "start
  // from a random pattern") and receives the best pattern found.
  virtual RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) = 0;
};

// InputError "<source>: /objective/type = "NAME": strategy S reads the difference image R, which
// this objective does not have" when `strategy` needs what `objective` lacks.
void check_objective(const Strategy& strategy, const Objective& objective, const std::string& source);

}  // namespace lp
