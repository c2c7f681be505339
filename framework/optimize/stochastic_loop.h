#pragma once
// The loop every stochastic strategy shares (the paper's Section 4.1, Figure 5): from the
// reference solution propose K candidates, evaluate them in parallel into slots indexed by
// candidate, pick the best serially (ties go to the lower index), accept or keep the reference.
// A strategy supplies only what differs: heuristics for a new reference, how candidate k of
// iteration i is made, and the accept rule.
//
// A candidate is a ChangeSet of the reference (objective/change_set.h). When the objective
// scores changes incrementally and a candidate changes few instances, the loop scores it from
// the changed instances alone; otherwise it builds the whole candidate pattern and evaluates
// that. Both give the same value bit for bit (objective.h), so the choice, made per candidate,
// never changes a result.
//
// Determinism: propose() must depend only on (reference, prepared state, seed, iteration, k),
// never on the thread or the order candidates run in; then z curves and the final pattern are
// bit-identical for any thread count.
#include <cstdint>
#include <span>
#include <string>

#include "framework/objective/objective.h"
#include "framework/optimize/strategy.h"

namespace lp {

class Proposer {
 public:
  virtual ~Proposer() = default;
  // Called for the starting reference and after every accepted candidate, never on rejection:
  // heuristics computed here are reused until the reference changes. `state` is the objective's
  // record of the reference (residual tiles etc.), or nullptr when it keeps none.
  virtual void prepare(const Pattern& reference, double z_reference, const ReferenceState* state) = 0;
  // Called serially before `iteration`'s candidates are proposed: a proposer that makes all K at
  // once (one written in Python, which cannot run on TBB's threads) makes them here, and
  // propose() hands out candidate k. It may throw; the loop then ends as if propose() threw.
  virtual void begin_iteration(const Pattern& /*reference*/, std::int64_t /*iteration*/, int /*candidates*/) {}
  // Called serially after `iteration`'s candidates are scored, before the choice: z[k] is
  // candidate k's, z_reference the reference's. A proposer may learn from it which of its moves
  // pay (the scores' bits are the same at any thread count, so what it learns is too).
  virtual void observe(std::int64_t /*iteration*/, std::span<const double> /*z*/, double /*z_reference*/) {}
  // Writes candidate k of `iteration` into `out` as a change of `reference` (`out` arrives
  // cleared, its capacity kept). Runs concurrently for distinct k, so it may only read shared
  // state.
  virtual void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const = 0;
  // Whether the best candidate becomes the reference. The paper's rule: strictly better.
  // Called serially once per iteration, in order, so it may keep state (an annealing schedule).
  virtual bool accept(double z_best, double z_reference, std::int64_t /*iteration*/) { return z_best < z_reference; }
  // Values of LoopSettings::columns for `iteration`, after its accept().
  virtual void fill_columns(std::int64_t /*iteration*/, std::span<double> /*out*/) const {}
};

struct LoopSettings {
  std::string strategy;  // reported to observers
  int candidates = 12;
  std::uint64_t seed = 1;
  int columns = 0;  // extra per-iteration values the proposer fills (Strategy::columns())
  // After an accepted best candidate, also accept every other strictly improving candidate whose
  // footprint meets no accepted one's and that changes no instance an accepted one changes,
  // taken in order of (z, k); where the objective's gains need not add (disjoint_changes_add()
  // false), each only if, scored again after those taken before it, it still lowers z. Needs an
  // objective that scores changes; ignored otherwise.
  bool accept_disjoint = false;
  // Score incremental candidates with Objective::screen_change(), which may return a lower bound
  // at least the reference's z for a candidate that cannot lower it: only for a proposer whose
  // accept() takes strictly better candidates alone and whose observe() reads nothing of the z of
  // those that are not (local_search's greedy runs).
  bool screen = false;
  std::int64_t max_instances = 0;  // several accepted changes together never exceed this (0: none)
};

// What the loop reports besides the observers' records.
struct LoopTotals {
  std::int64_t incremental = 0;  // candidates scored from their changes
  std::int64_t full = 0;         // candidates evaluated whole
  std::int64_t moves = 0;        // accepted candidates (more than one per iteration with accept_disjoint)
};

// Runs until a stop rule made from `budget` (stop_rules.h: asked before every iteration and after
// its observers) or an observer stops it; `inout` starts as the reference and ends as the best
// pattern seen; times are on the budget's clock. Evaluates with TBB in the calling arena (limit threads with
// tbb::global_control or a task_arena around the call).
RunSummary run_stochastic_loop(const Objective& objective, Proposer& proposer, const LoopSettings& settings,
                               Pattern& inout, const Budget& budget, const Observers& observers,
                               LoopTotals* totals = nullptr);

}  // namespace lp
