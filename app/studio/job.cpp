#include "app/studio/job.h"

namespace lp::studio {

void PauseGate::pause() {
  std::lock_guard lock(mutex_);
  if (!released_) paused_ = true;
}

void PauseGate::resume() {
  {
    std::lock_guard lock(mutex_);
    paused_ = false;
  }
  cv_.notify_all();
}

void PauseGate::release() {
  {
    std::lock_guard lock(mutex_);
    paused_ = false;
    released_ = true;
  }
  cv_.notify_all();
}

bool PauseGate::paused() const {
  std::lock_guard lock(mutex_);
  return paused_;
}

void PauseGate::wait() {
  std::unique_lock lock(mutex_);
  if (!paused_) return;
  // From when the work stands still, not from the request: the step under way still counts.
  clock_.pause();
  cv_.wait(lock, [&] { return !paused_; });
  clock_.resume();
}

void Job::finish(const std::string& s, const std::string& m) {
  std::lock_guard lock(mutex);
  state = s;
  message = m;
}

bool Job::running() const {
  std::lock_guard lock(mutex);
  return state == "running";
}

}  // namespace lp::studio
