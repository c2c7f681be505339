#include "framework/optimize/stochastic_loop.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace lp {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Budget rules checked before an iteration starts; false if none fires.
bool out_of_budget(const Budget& b, std::int64_t iterations, std::int64_t evaluations, double wall, StopReason& why) {
  if (b.interrupt && b.interrupt->load(std::memory_order_relaxed)) return why = StopReason::Interrupted, true;
  if (b.max_iterations > 0 && iterations >= b.max_iterations) return why = StopReason::IterationLimit, true;
  if (b.max_evaluations > 0 && evaluations >= b.max_evaluations) return why = StopReason::EvaluationLimit, true;
  if (b.max_seconds > 0 && wall >= b.max_seconds) return why = StopReason::TimeLimit, true;
  return false;
}

}  // namespace

RunSummary run_stochastic_loop(const Objective& objective, Proposer& proposer, const LoopSettings& settings,
                               Pattern& inout, const Budget& budget, const Observers& observers) {
  if (settings.candidates < 1) throw std::invalid_argument("run_stochastic_loop: candidates must be >= 1");
  const int K = settings.candidates;
  const auto t0 = Clock::now();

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
  StopReason why = StopReason::IterationLimit;
  bool stopped = false;
  if (z_ref <= budget.z0) why = StopReason::Converged, stopped = true;
  while (!stopped && !out_of_budget(budget, iteration, evaluations, seconds_since(t0), why)) {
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
    rec.wall_s = seconds_since(t0);
    rec.accepted = accepted;
    rec.instances = static_cast<std::int32_t>(reference.instances.size());
    rec.z_candidates = z;
    if (!columns.empty()) {
      proposer.fill_columns(iteration, columns);
      rec.columns = columns;
    }
    ++iteration;
    for (auto* o : observers)
      if (o->on_iteration(rec, reference) == Action::Stop) why = StopReason::ObserverStop, stopped = true;
    if (z_ref <= budget.z0) why = StopReason::Converged, stopped = true;
  }

  summary.reason = why;
  summary.iterations = iteration;
  summary.evaluations = evaluations;
  summary.z_final = z_best;
  summary.wall_s = seconds_since(t0);
  summary.instances = static_cast<std::int64_t>(best.instances.size());
  inout.instances = std::move(best.instances);
  for (auto* o : observers) o->end(summary, inout);
  return summary;
}

}  // namespace lp
