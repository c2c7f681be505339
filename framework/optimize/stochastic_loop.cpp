#include "framework/optimize/stochastic_loop.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framework/optimize/run_clock.h"
#include "framework/optimize/stop_rules.h"

namespace lp {

namespace {

// Scoring a change costs about one pass over the pixels of each instance it touches (old and new
// of a replacement); a whole evaluation, one pass over every instance's. Either gives the same
// value, so this only decides speed.
bool score_incrementally(const ChangeSet& c, std::size_t reference_size) {
  return 2 * c.touched_instances() <= reference_size + 16;
}

// The reference and what the objective keeps of it, moved together.
struct Reference {
  Pattern pattern;
  double z = 0.0;
  std::unique_ptr<ReferenceState> state;  // null when the objective scores no changes
};

}  // namespace

RunSummary run_stochastic_loop(const Objective& objective, Proposer& proposer, const LoopSettings& settings,
                               Pattern& inout, const Budget& budget, const Observers& observers, LoopTotals* totals) {
  if (settings.candidates < 1) throw std::invalid_argument("run_stochastic_loop: candidates must be >= 1");
  const int K = settings.candidates;
  const RunClock& clock = budget.run_clock();
  const double t0 = clock.seconds();
  StopRules rules = make_stop_rules(budget);
  LoopTotals local_totals;
  LoopTotals& tot = totals ? *totals : local_totals;
  tot = {};

  tbb::enumerable_thread_specific<std::unique_ptr<ObjectiveScratch>> scratch([&] { return objective.make_scratch(); });
  const auto serial_scratch = objective.make_scratch();
  const bool incremental = objective.supports_changes();
  const bool disjoint = settings.accept_disjoint && incremental;

  Reference ref;
  ref.pattern = inout;
  if (incremental) {
    ref.state = objective.make_reference(ref.pattern, *serial_scratch);
    ref.z = ref.state->z;
  } else {
    ref.z = objective.evaluate(ref.pattern, *serial_scratch);
  }
  std::int64_t evaluations = 1;

  // Slots: one candidate per index, so the hot path reuses existing capacity.
  std::vector<ChangeSet> changes(K);
  std::vector<Pattern> slots(K);  // whole candidates, built only when a change is evaluated whole
  std::vector<Footprint> touched(K);
  std::vector<char> whole(K, 0);
  std::vector<double> z(K, 0.0);
  std::vector<int> order(K);
  std::vector<int> taken;
  ChangeSet combined;
  std::vector<double> columns(static_cast<std::size_t>(std::max(0, settings.columns)), 0.0);
  // The best pattern seen: while the reference is the best (every greedy run, always) it is not
  // copied; it is copied only before an accepted change makes the reference worse than it.
  Pattern best;
  bool best_is_reference = true;
  double z_best = ref.z;

  RunSummary summary;
  summary.z_initial = ref.z;
  RunInfo info{settings.strategy, K, settings.seed, ref.z, static_cast<std::int64_t>(ref.pattern.instances.size()),
               objective.quality_reference()};
  for (auto* o : observers) o->begin(info, ref.pattern);

  proposer.prepare(ref.pattern, ref.z, ref.state.get());
  std::int64_t iteration = 0;
  auto state = [&](StopPoint point) {
    return LoopState{point, iteration, evaluations, clock.seconds() - t0, ref.z, z_best};
  };
  std::optional<StopReason> why = rules.check(state(StopPoint::BeforeIteration));
  while (!why) {
    const std::size_t n = ref.pattern.instances.size();
    proposer.begin_iteration(ref.pattern, iteration, K);
    tbb::parallel_for(0, K, [&](int k) {
      ObjectiveScratch& s = *scratch.local();
      ChangeSet& c = changes[k];
      c.clear();
      proposer.propose(ref.pattern, iteration, k, c);
      whole[k] = !(incremental && score_incrementally(c, n));
      if (whole[k]) {
        apply_change(ref.pattern, c, slots[k]);
        z[k] = objective.evaluate(slots[k], s);
        touched[k] = {0, 0, ref.pattern.width, ref.pattern.height};
      } else {
        z[k] = objective.evaluate_change(*ref.state, ref.pattern, c, s, &touched[k]);
      }
    });
    evaluations += K;
    int pick = 0;
    double z_max = z[0];
    for (int k = 0; k < K; ++k) {
      whole[k] ? ++tot.full : ++tot.incremental;
      if (z[k] < z[pick]) pick = k;
      if (z[k] > z_max) z_max = z[k];
    }
    const double z_pick = z[pick];
    const bool accepted = proposer.accept(z_pick, ref.z, iteration);
    if (accepted) {
      taken.assign(1, pick);
      if (disjoint && z_pick < ref.z) {
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return z[a] < z[b]; });
        std::int64_t count = static_cast<std::int64_t>(n) + static_cast<std::int64_t>(changes[pick].added.size()) -
                             static_cast<std::int64_t>(changes[pick].removed.size());
        for (int k : order) {
          if (!(z[k] < ref.z)) break;
          if (k == pick || whole[k]) continue;
          const std::int64_t grows = static_cast<std::int64_t>(changes[k].added.size()) -
                                     static_cast<std::int64_t>(changes[k].removed.size());
          if (settings.max_instances > 0 && grows > 0 && count + grows > settings.max_instances) continue;
          const bool clash = std::any_of(taken.begin(), taken.end(), [&](int t) {
            return touched[t].intersects(touched[k]) || share_instances(changes[t], changes[k]);
          });
          if (clash) continue;
          taken.push_back(k);
          count += grows;
        }
      }
      const ChangeSet* change = &changes[pick];
      if (taken.size() > 1) {
        combined = changes[taken[0]];
        for (std::size_t t = 1; t < taken.size(); ++t) merge_changes(combined, changes[taken[t]]);
        change = &combined;
      }
      double z_new = z_pick;
      if (ref.state) {
        if (score_incrementally(*change, n)) {
          objective.apply_change(*ref.state, ref.pattern, *change, *serial_scratch);
        } else {
          apply_change(ref.pattern, *change, slots[pick]);
          ref.state = objective.make_reference(slots[pick], *serial_scratch);
        }
        z_new = ref.state->z;
      }
      if (best_is_reference && z_new > z_best) {
        best = ref.pattern;
        best_is_reference = false;
      }
      apply_change(ref.pattern, *change);
      ref.z = z_new;
      summary.accepted += 1;
      tot.moves += static_cast<std::int64_t>(taken.size());
      if (ref.z < z_best) {
        z_best = ref.z;
        best_is_reference = true;
      }
      proposer.prepare(ref.pattern, ref.z, ref.state.get());
    }

    IterationRecord rec;
    rec.iteration = iteration;
    rec.evaluations = evaluations;
    rec.z_min = z_pick;
    rec.z_max = z_max;
    rec.z_reference = ref.z;
    rec.wall_s = clock.seconds() - t0;
    rec.accepted = accepted;
    rec.instances = static_cast<std::int32_t>(ref.pattern.instances.size());
    rec.z_candidates = z;
    if (!columns.empty()) {
      proposer.fill_columns(iteration, columns);
      rec.columns = columns;
    }
    ++iteration;
    for (auto* o : observers)
      if (o->on_iteration(rec, ref.pattern) == Action::Stop) why = StopReason::ObserverStop;
    if (auto rule = rules.check(state(StopPoint::AfterIteration))) why = rule;
    if (!why) why = rules.check(state(StopPoint::BeforeIteration));
  }

  summary.reason = *why;
  summary.iterations = iteration;
  summary.evaluations = evaluations;
  summary.z_final = z_best;
  summary.wall_s = clock.seconds() - t0;
  inout.instances = best_is_reference ? std::move(ref.pattern.instances) : std::move(best.instances);
  summary.instances = static_cast<std::int64_t>(inout.instances.size());
  for (auto* o : observers) o->end(summary, inout);
  return summary;
}

}  // namespace lp
