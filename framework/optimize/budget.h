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

namespace lp {

class ObjectReader;
class RunClock;

struct Budget {
  double z0 = 0.0;  // converged once the reference has z <= z0 (0: only at a perfect match)
  double max_seconds = 0.0;  // on `clock`
  std::int64_t max_iterations = 0;
  std::int64_t max_evaluations = 0;
  const std::atomic<bool>* interrupt = nullptr;  // the artist's stop (SIGINT/SIGTERM), checked per iteration
  // What max_seconds and the records' wall_s are measured on; null: steady_clock. A caller that
  // pauses a run (blocking in an observer) gives a PausableClock, so paused time is not spent.
  const RunClock* clock = nullptr;

  bool limits_given() const { return max_seconds > 0.0 || max_iterations > 0 || max_evaluations > 0; }
  const RunClock& run_clock() const;  // `clock`, or the steady clock
};

// The keys of the limits (a pipeline stage may give these), and with z0 those of "stop".
inline constexpr std::array<const char*, 3> kLimitKeys = {"max_seconds", "max_iterations", "max_evaluations"};
inline constexpr std::array<const char*, 4> kStopKeys = {"max_seconds", "max_iterations", "max_evaluations", "z0"};

// Reads the kLimitKeys present in `r` into `b`; a negative value is an InputError naming it.
void read_budget_limits(ObjectReader& r, Budget& b);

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
