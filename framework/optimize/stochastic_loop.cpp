#include "framework/optimize/stochastic_loop.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framework/optimize/loop_steps.h"
#include "framework/optimize/run_clock.h"
#include "framework/optimize/stochastic_loop_accept.h"
#include "framework/optimize/stop_rules.h"

namespace lp {

namespace {

// The most candidates a task proposes and scores in one go (one scratch lookup, fewer tasks); fewer
// for small K, which then still spreads over 8 threads (TBB splits a range down to between half
// the grain and the grain).
constexpr int kMaxChunk = 16;

bool score_incrementally(const ChangeSet& c, std::size_t reference_size) {
  return score_change_incrementally(c, reference_size);
}

// The reference and what the objective keeps of it, moved together.
struct Reference {
  Pattern pattern;
  double z = 0.0;
  std::unique_ptr<ReferenceState> state;  // null when the objective scores no changes
};

// One run of the loop: its steps in the order the header describes them (propose and score,
// choose, accept, record), over the state they share.
class LoopRun {
 public:
  LoopRun(const Objective& objective, Proposer& proposer, const LoopSettings& settings, const Pattern& start,
          LoopTotals& totals)
      : objective_(objective), proposer_(proposer), settings_(settings), totals_(totals), slots_(settings.candidates),
        scratch_([&objective] { return objective.make_scratch(); }), serial_scratch_(objective.make_scratch()),
        incremental_(objective.supports_changes()), take_disjoint_(settings.accept_disjoint && incremental_),
        gains_add_(objective.disjoint_changes_add()),
        screen_(settings.screen && incremental_ && objective.screens_changes()),
        columns_(static_cast<std::size_t>(std::max(0, settings.columns)), 0.0) {
    ref_.pattern = start;
    if (incremental_) {
      ref_.state = objective.make_reference(ref_.pattern, *serial_scratch_);
      if (screen_) objective.prepare_screening(*ref_.state, *serial_scratch_);
      ref_.z = ref_.state->z;
    } else {
      ref_.z = objective.evaluate(ref_.pattern, *serial_scratch_);
    }
    z_best_ = ref_.z;
  }

  const Reference& reference() const { return ref_; }
  double z_best() const { return z_best_; }
  // The best pattern seen, moved out at the end.
  std::vector<Instance> take_best() {
    return best_is_reference_ ? std::move(ref_.pattern.instances) : std::move(best_.instances);
  }

  // Propose: candidate k of `iteration` into slot k; score: from its change alone when that is
  // cheaper, else whole. In parallel over chunks of candidates; each slot written by one task.
  void propose_and_score(std::int64_t iteration) {
    proposer_.begin_iteration(ref_.pattern, iteration, slots_.size());
    tbb::parallel_for(
        tbb::blocked_range<int>(0, slots_.size(), std::clamp(slots_.size() / 8, 1, kMaxChunk)),
        [&](const tbb::blocked_range<int>& r) { propose_and_score_chunk(iteration, r.begin(), r.end()); });
    for (int k = 0; k < slots_.size(); ++k) slots_.whole[k] ? ++totals_.full : ++totals_.incremental;
    proposer_.observe(iteration, slots_.z, ref_.z);
  }

  // Candidates [b, e): proposed, then scored from the change or, where that costs more, whole.
  // Every z depends on its candidate alone, so how TBB chunks the range changes no bit.
  void propose_and_score_chunk(std::int64_t iteration, int b, int e) {
    const std::size_t n = ref_.pattern.instances.size();
    ObjectiveScratch& s = *scratch_.local();
    for (int k = b; k < e; ++k) {
      ChangeSet& c = slots_.changes[k];
      c.clear();
      proposer_.propose(ref_.pattern, iteration, k, c);
      slots_.whole[k] = !(incremental_ && score_incrementally(c, n));
      if (!slots_.whole[k]) {
        slots_.z[k] = screen_ ? objective_.screen_change(*ref_.state, ref_.pattern, c, s, &slots_.touched[k])
                              : objective_.evaluate_change(*ref_.state, ref_.pattern, c, s, &slots_.touched[k]);
        continue;
      }
      apply_change(ref_.pattern, c, slots_.patterns[k]);
      slots_.z[k] = objective_.evaluate(slots_.patterns[k], s);
      slots_.touched[k] = {0, 0, ref_.pattern.width, ref_.pattern.height};
    }
  }

  // Choose the best candidate and ask the proposer whether it becomes the reference.
  bool choose(std::int64_t iteration, Choice& choice) {
    choice = choose_best(slots_.z);
    return proposer_.accept(slots_.z[choice.pick], ref_.z, iteration);
  }

  // Accept the chosen candidate (and, with accept_disjoint, the improving ones beside it where
  // the objective says disjoint changes add).
  void accept(int pick) {
    const std::size_t n = ref_.pattern.instances.size();
    std::vector<int> taken = {pick};
    if (take_disjoint_ && slots_.z[pick] < ref_.z)
      taken = disjoint_improvements(slots_, pick, ref_.z, n, settings_.max_instances);
    if (taken.size() > 1 && ref_.state) {
      taken_changes_.clear();
      for (int t : taken) taken_changes_.push_back(&slots_.changes[t]);
      if (can_apply_in_turn(ref_.pattern, taken_changes_)) {
        finish_accept(gains_add_ ? accept_in_turn() : accept_improving_in_turn());
        return;
      }
    }
    if (!gains_add_) taken = {pick};  // only in turn can the others be scored again
    const ChangeSet* change = &slots_.changes[pick];
    if (taken.size() > 1) {
      combined_ = slots_.changes[taken[0]];
      for (std::size_t t = 1; t < taken.size(); ++t) merge_changes(combined_, slots_.changes[taken[t]]);
      change = &combined_;
    }
    double z_new = slots_.z[pick];
    if (ref_.state) {
      if (score_incrementally(*change, n)) {
        objective_.apply_change(*ref_.state, ref_.pattern, *change, *serial_scratch_);
      } else {
        apply_change(ref_.pattern, *change, slots_.patterns[pick]);
        ref_.state = objective_.make_reference(slots_.patterns[pick], *serial_scratch_);
        if (screen_) objective_.prepare_screening(*ref_.state, *serial_scratch_);
      }
      z_new = ref_.state->z;
    }
    keep_best_before(z_new);
    apply_change(ref_.pattern, *change);
    ref_.z = z_new;
    finish_accept(taken.size());
  }

  // The taken changes one by one (stochastic_loop_accept.h), straight onto the reference pattern.
  // Each lowers z and their footprints are apart, so z nearly always falls; where in_motion's
  // frame sums round it above the best (or any objective's would), the reference that was best is
  // rebuilt from the few instances the changes replaced or removed, not kept as a whole copy.
  std::size_t accept_in_turn() {
    const bool keep = best_is_reference_;
    if (keep) save_taken(ref_.pattern, taken_changes_, taken_);
    apply_in_turn(objective_, *ref_.state, ref_.pattern, taken_changes_, *serial_scratch_, remapped_);
    if (keep && ref_.state->z > z_best_) {
      rebuild_reference(ref_.pattern, taken_, best_);
      best_is_reference_ = false;
    }
    ref_.z = ref_.state->z;
    return taken_changes_.size();
  }

  // Where gains need not add (in_motion's motion term): the taken changes in turn, each after the
  // first scored again on the state the earlier ones left and kept only if it still lowers z
  // (stochastic_loop_accept.h). z falls at every step, so the reference stays the best.
  std::size_t accept_improving_in_turn() {
    const std::size_t applied =
        apply_improving_in_turn(objective_, *ref_.state, ref_.pattern, taken_changes_, *serial_scratch_, remapped_);
    ref_.z = ref_.state->z;
    return applied;
  }

  // The best pattern is copied only before an accepted change makes the reference worse than it.
  void keep_best_before(double z_new) {
    if (best_is_reference_ && z_new > z_best_) {
      best_ = ref_.pattern;
      best_is_reference_ = false;
    }
  }

  void finish_accept(std::size_t moves) {
    totals_.moves += static_cast<std::int64_t>(moves);
    if (ref_.z < z_best_) {
      z_best_ = ref_.z;
      best_is_reference_ = true;
    }
    proposer_.prepare(ref_.pattern, ref_.z, ref_.state.get());
  }

  // Record: the iteration as observers see it.
  IterationRecord record(std::int64_t iteration, std::int64_t evaluations, double wall_s, const Choice& choice,
                         bool accepted) {
    IterationRecord rec;
    rec.iteration = iteration;
    rec.evaluations = evaluations;
    rec.z_min = slots_.z[choice.pick];
    rec.z_max = choice.z_max;
    rec.z_reference = ref_.z;
    rec.wall_s = wall_s;
    rec.accepted = accepted;
    rec.instances = static_cast<std::int32_t>(ref_.pattern.instances.size());
    rec.z_candidates = slots_.z;
    if (!columns_.empty()) {
      proposer_.fill_columns(iteration, columns_);
      rec.columns = columns_;
    }
    return rec;
  }

 private:
  const Objective& objective_;
  Proposer& proposer_;
  const LoopSettings& settings_;
  LoopTotals& totals_;
  CandidateSlots slots_;
  tbb::enumerable_thread_specific<std::unique_ptr<ObjectiveScratch>> scratch_;
  std::unique_ptr<ObjectiveScratch> serial_scratch_;
  bool incremental_;
  bool take_disjoint_;  // accept_disjoint, where changes are scored incrementally
  bool gains_add_;      // the objective's disjoint_changes_add(): else each taken change is scored again
  bool screen_;         // settings.screen, where the objective screens changes
  Reference ref_;
  ChangeSet combined_;
  std::vector<const ChangeSet*> taken_changes_;  // accepted together, in the order taken
  ChangeSet remapped_;
  TakenInstances taken_;  // what accept_in_turn() needs to rebuild the reference
  std::vector<double> columns_;
  Pattern best_;
  bool best_is_reference_ = true;  // while the reference is the best (every greedy run) it is not copied
  double z_best_ = 0.0;
};

}  // namespace

RunSummary run_stochastic_loop(const Objective& objective, Proposer& proposer, const LoopSettings& settings,
                               Pattern& inout, const Budget& budget, const Observers& observers, LoopTotals* totals) {
  if (settings.candidates < 1) throw std::invalid_argument("run_stochastic_loop: candidates must be >= 1");
  const RunClock& clock = budget.run_clock();
  const double t0 = clock.seconds();
  StopRules rules = make_stop_rules(budget);
  LoopTotals local_totals;
  LoopTotals& tot = totals ? *totals : local_totals;
  tot = {};
  LoopRun run(objective, proposer, settings, inout, tot);
  std::int64_t evaluations = 1;

  RunSummary summary;
  summary.z_initial = run.reference().z;
  RunInfo info{settings.strategy,
               settings.candidates,
               settings.seed,
               run.reference().z,
               static_cast<std::int64_t>(run.reference().pattern.instances.size()),
               objective.quality_reference()};
  for (auto* o : observers) o->begin(info, run.reference().pattern);
  proposer.prepare(run.reference().pattern, run.reference().z, run.reference().state.get());

  std::int64_t iteration = 0;
  auto state = [&](StopPoint point) {
    return LoopState{point, iteration, evaluations, clock.seconds() - t0, run.reference().z, run.z_best()};
  };
  std::optional<StopReason> why = rules.check(state(StopPoint::BeforeIteration));
  while (!why) {
    run.propose_and_score(iteration);
    evaluations += settings.candidates;
    Choice choice;
    const bool accepted = run.choose(iteration, choice);
    if (accepted) {
      run.accept(choice.pick);
      summary.accepted += 1;
    }
    const IterationRecord rec = run.record(iteration, evaluations, clock.seconds() - t0, choice, accepted);
    ++iteration;
    for (auto* o : observers)
      if (o->on_iteration(rec, run.reference().pattern) == Action::Stop) why = StopReason::ObserverStop;
    if (auto rule = rules.check(state(StopPoint::AfterIteration))) why = rule;
    if (!why) why = rules.check(state(StopPoint::BeforeIteration));
  }

  summary.reason = *why;
  summary.iterations = iteration;
  summary.evaluations = evaluations;
  summary.z_final = run.z_best();
  summary.wall_s = clock.seconds() - t0;
  inout.instances = run.take_best();
  summary.instances = static_cast<std::int64_t>(inout.instances.size());
  for (auto* o : observers) o->end(summary, inout);
  return summary;
}

}  // namespace lp
