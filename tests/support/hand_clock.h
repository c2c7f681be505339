#pragma once
// A run clock a test sets by hand, so time limits can be tested without sleeping.
#include "framework/optimize/run_clock.h"

namespace lp::test {

struct HandClock final : RunClock {
  explicit HandClock(double start) : now(start) {}
  double seconds() const override { return now; }
  double now;
};

}  // namespace lp::test
