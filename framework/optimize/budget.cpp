#include "framework/optimize/budget.h"

#include <algorithm>

#include "framework/optimize/run_clock.h"

namespace lp {

namespace {

// A part's limit: whole's remainder `rest` (valid only where whole has a limit) capped by its own.
template <class T>
T tighter(T own, bool whole_limited, T rest) {
  if (!whole_limited) return own;
  return own > 0 ? std::min(own, rest) : rest;
}

}  // namespace

const RunClock& Budget::run_clock() const { return clock ? *clock : steady_run_clock(); }

std::optional<Budget> budget_for_part(const Budget& whole, const Budget& own, const BudgetUse& used) {
  const double seconds_left = whole.max_seconds - used.seconds;
  const std::int64_t iterations_left = whole.max_iterations - used.iterations;
  const std::int64_t evaluations_left = whole.max_evaluations - used.evaluations;
  if ((whole.max_seconds > 0 && seconds_left <= 0) || (whole.max_iterations > 0 && iterations_left <= 0) ||
      (whole.max_evaluations > 0 && evaluations_left <= 0))
    return std::nullopt;
  Budget part = whole;
  part.max_seconds = tighter(own.max_seconds, whole.max_seconds > 0, seconds_left);
  part.max_iterations = tighter(own.max_iterations, whole.max_iterations > 0, iterations_left);
  part.max_evaluations = tighter(own.max_evaluations, whole.max_evaluations > 0, evaluations_left);
  return part;
}

}  // namespace lp
