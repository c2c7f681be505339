#pragma once
// A run's limits, in the one type every reader and user of them shares: the config's "stop"
// block, a pipeline stage's own keys, a sweep's "budget" block (merged into "stop"), the shared
// loop, ceres_refine, every pipeline stage and the progress line. The loop turns a Budget into
// stop rules (stop_rules.h). Zero limits mean "no limit".
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "framework/core/option_spec.h"

namespace lp {

class RunClock;

struct Budget {
  double z0 = 0.0;           // converged once the reference has z <= z0 (0: only at a perfect match)
  double max_seconds = 0.0;  // on `clock`
  std::int64_t max_iterations = 0;
  std::int64_t max_evaluations = 0;
  const std::atomic<bool>* interrupt = nullptr;  // the artist's stop (SIGINT/SIGTERM), checked per iteration
  // What max_seconds and the records' wall_s are measured on; null: steady_clock. A caller that
  // pauses a run (blocking in an observer) gives a PausableClock, so paused time is not spent.
  const RunClock* clock = nullptr;
  // Converged once z has stalled (rule_stalled.h): z_best improved by at most converge_threshold
  // of itself over the last max(converge_window_s, converge_fraction x elapsed) seconds. Off in a
  // Budget made in code, on in a config's "stop" (RunConfig::stop). It watches wall time, so it
  // never applies to a run given max_iterations or max_evaluations: such a run does exactly the
  // work it was given, same seed same bits on any machine (converge_applies()).
  bool converge = false;
  double converge_window_s = 2.0;
  double converge_fraction = 0.1;
  double converge_threshold = 1e-4;

  bool limits_given() const { return max_seconds > 0.0 || max_iterations > 0 || max_evaluations > 0; }
  bool converge_applies() const { return converge && max_iterations == 0 && max_evaluations == 0; }
  const RunClock& run_clock() const;  // `clock`, or the steady clock

  // The "stop" block's keys, read and listed through the option specs: z0, the run's limits and
  // the convergence rule.
  template <class V>
  void describe(V& v) {
    v.number("z0", z0, Range{0, 1}, "stop when the reference's z is at most this (0: only at a perfect match)");
    v.number("max_seconds", max_seconds, at_least(0), "wall-clock limit of the whole run",
             {.unit = "s", .note = "0: no limit"});
    v.integer("max_iterations", max_iterations, at_least(0), "iteration limit",
              {.note = "0: no limit", .says_integer = false});
    v.integer("max_evaluations", max_evaluations, at_least(0), "candidate evaluation limit",
              {.note = "0: no limit", .says_integer = false});
    v.boolean("converge", converge,
              "stop once z has stopped improving (converge_*); never in a run given max_iterations or max_evaluations, "
              "which does exactly that work");
    v.number("converge_window_s", converge_window_s, above(0),
             "converged: no improvement above converge_threshold over the last max(this, converge_fraction x elapsed)",
             {.unit = "s"});
    v.number("converge_fraction", converge_fraction, closed_open(0, 1),
             "the window's share of the elapsed time, so a long run needs a longer stall");
    v.number("converge_threshold", converge_threshold, closed_open(0, 1),
             "the relative improvement of z over the window that still counts as improving (0: any)");
  }
};

// A pipeline stage's own limits (kLimitKeys), as its strategy block gives them.
struct StageLimits {
  Budget budget;
  template <class V>
  void describe(V& v) {
    v.number("max_seconds", budget.max_seconds, at_least(0), "this stage's wall-clock limit",
             {.unit = "s", .note = "0: no limit"});
    v.integer("max_iterations", budget.max_iterations, at_least(0), "this stage's iteration limit",
              {.note = "0: no limit", .says_integer = false});
    v.integer("max_evaluations", budget.max_evaluations, at_least(0), "this stage's candidate evaluation limit",
              {.note = "0: no limit", .says_integer = false});
  }
};

// The keys of the limits (a pipeline stage may give these), and with z0 those of "stop".
inline constexpr std::array<const char*, 3> kLimitKeys = {"max_seconds", "max_iterations", "max_evaluations"};
inline constexpr std::array<const char*, 4> kStopKeys = {"max_seconds", "max_iterations", "max_evaluations", "z0"};

// What part of a run has used of its budget so far.
struct BudgetUse {
  double seconds = 0.0;
  std::int64_t iterations = 0, evaluations = 0;
};

// The budget of the next part of a run (a pipeline stage) whose own limits are `own`: each limit
// is the tighter of its own and what `whole` has left after `used`; z0, the interrupt and the
// clock are whole's. Nothing when a limit of `whole` is used up: the part must not run.
std::optional<Budget> budget_for_part(const Budget& whole, const Budget& own, const BudgetUse& used);

}  // namespace lp
