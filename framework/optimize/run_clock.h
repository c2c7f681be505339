#pragma once
// What a run measures its time on: max_seconds, the records' wall_s, the pipeline's remainder.
// Only differences of seconds() mean anything. The default is std::chrono::steady_clock; a
// caller that pauses a run gives a PausableClock (pausable_clock.h) in Budget::clock.
namespace lp {

class RunClock {
 public:
  virtual ~RunClock() = default;
  // Monotonic seconds; may be called from any thread.
  virtual double seconds() const = 0;
};

const RunClock& steady_run_clock();

}  // namespace lp
