#pragma once
// A run clock that stands still while paused: the studio pauses a run by blocking in an
// observer, and the time it stands there must not count toward max_seconds (nor show in wall_s).
// pause() and resume() may be called from any thread; a second pause() while paused, or a
// resume() while running, does nothing.
#include <mutex>

#include "framework/optimize/run_clock.h"

namespace lp {

class PausableClock final : public RunClock {
 public:
  // `source` is the time that runs on underneath (a test gives a hand-driven one); it must outlive this.
  explicit PausableClock(const RunClock& source = steady_run_clock());
  double seconds() const override;
  void pause();
  void resume();
  bool paused() const;

 private:
  const RunClock& source_;
  mutable std::mutex mutex_;
  double paused_total_ = 0.0;  // seconds of source_ spent paused, before the current pause
  double paused_at_ = 0.0;     // source_ time of the current pause
  bool paused_ = false;
};

}  // namespace lp
