#include "framework/optimize/stochastic_loop.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framework/optimize/run_clock.h"
#include "framework/optimize/stop_rules.h"

namespace lp {

RunSummary run_stochastic_loop(const Objective& objective, Proposer& proposer, const LoopSettings& settings,
                               Pattern& inout, const Budget& budget, const Observers& observers) {
  if (settings.candidates < 1) throw std::invalid_argument("run_stochastic_loop: candidates must be >= 1");
  const int K = settings.candidates;
  const RunClock& clock = budget.run_clock();
  const double t0 = clock.seconds();
  StopRules rules = make_stop_rules(budget);

  tbb::enumerable_thread_specific<Scratch> scratch;
  Pattern reference = inout;
  double z_ref = objective.evaluate(reference, scratch.local());
  std::int64_t evaluations = 1;

  // Slots: one preallocated candidate per index, so the hot path copies into existing capacity.
  std::vector<Pattern> slots(K, reference);
  std::vector<double> z(K, 0.0);
  std::vector<double> columns(static_cast<std::size_t>(std::max(0, settings.columns)), 0.0);
  Pattern best = reference;
  double z_best = z_ref;

  RunSummary summary;
  summary.z_initial = z_ref;
  RunInfo info{settings.strategy, K, settings.seed, z_ref, static_cast<std::int64_t>(reference.instances.size())};
  for (auto* o : observers) o->begin(info, reference);

  proposer.prepare(reference, z_ref);
  std::int64_t iteration = 0;
  auto state = [&](StopPoint point) {
    return LoopState{point, iteration, evaluations, clock.seconds() - t0, z_ref, z_best};
  };
  std::optional<StopReason> why = rules.check(state(StopPoint::BeforeIteration));
  while (!why) {
    tbb::parallel_for(0, K, [&](int k) {
      proposer.propose(reference, iteration, k, slots[k]);
      z[k] = objective.evaluate(slots[k], scratch.local());
    });
    evaluations += K;
    int pick = 0;
    double z_max = z[0];
    for (int k = 1; k < K; ++k) {
      if (z[k] < z[pick]) pick = k;
      if (z[k] > z_max) z_max = z[k];
    }
    const bool accepted = proposer.accept(z[pick], z_ref, iteration);
    if (accepted) {
      std::swap(reference, slots[pick]);
      z_ref = z[pick];
      ++summary.accepted;
      if (z_ref < z_best) {
        z_best = z_ref;
        best.instances = reference.instances;
      }
      proposer.prepare(reference, z_ref);
    }

    IterationRecord rec;
    rec.iteration = iteration;
    rec.evaluations = evaluations;
    rec.z_min = z[pick];
    rec.z_max = z_max;
    rec.z_reference = z_ref;
    rec.wall_s = clock.seconds() - t0;
    rec.accepted = accepted;
    rec.instances = static_cast<std::int32_t>(reference.instances.size());
    rec.z_candidates = z;
    if (!columns.empty()) {
      proposer.fill_columns(iteration, columns);
      rec.columns = columns;
    }
    ++iteration;
    for (auto* o : observers)
      if (o->on_iteration(rec, reference) == Action::Stop) why = StopReason::ObserverStop;
    if (auto rule = rules.check(state(StopPoint::AfterIteration))) why = rule;
    if (!why) why = rules.check(state(StopPoint::BeforeIteration));
  }

  summary.reason = *why;
  summary.iterations = iteration;
  summary.evaluations = evaluations;
  summary.z_final = z_best;
  summary.wall_s = clock.seconds() - t0;
  summary.instances = static_cast<std::int64_t>(best.instances.size());
  inout.instances = std::move(best.instances);
  for (auto* o : observers) o->end(summary, inout);
  return summary;
}

}  // namespace lp
