#include "framework/optimize/run_clock.h"

#include <chrono>

namespace lp {

namespace {

class SteadyClock final : public RunClock {
 public:
  double seconds() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
};

}  // namespace

const RunClock& steady_run_clock() {
  static const SteadyClock clock;
  return clock;
}

}  // namespace lp
