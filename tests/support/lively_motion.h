#pragma once
// The motion in_motion's tests score in: groups sway a third of a small frame, so instances cross
// group boundaries and leave the frame in some frames only; ids past the pool of 8 share signals
// at their own shifts.
#include <cstdint>

#include "framework/animate/animation_options.h"

namespace lp::test {

inline AnimationOptions lively_motion(std::uint64_t seed) {
  AnimationOptions o;
  o.seed = seed;
  o.groups = 3;
  o.signal_pool = 8;
  o.group.major = 14;
  o.group.range = 20;
  o.instance.offset = 3;
  return o;
}

}  // namespace lp::test
