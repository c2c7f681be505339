#include "framework/optimize/pausable_clock.h"

namespace lp {

PausableClock::PausableClock(const RunClock& source) : source_(source) {}

double PausableClock::seconds() const {
  std::lock_guard lock(mutex_);
  return (paused_ ? paused_at_ : source_.seconds()) - paused_total_;
}

void PausableClock::pause() {
  std::lock_guard lock(mutex_);
  if (paused_) return;
  paused_at_ = source_.seconds();
  paused_ = true;
}

void PausableClock::resume() {
  std::lock_guard lock(mutex_);
  if (!paused_) return;
  paused_total_ += source_.seconds() - paused_at_;
  paused_ = false;
}

bool PausableClock::paused() const {
  std::lock_guard lock(mutex_);
  return paused_;
}

}  // namespace lp
