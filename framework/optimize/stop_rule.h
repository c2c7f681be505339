#pragma once
// One reason a run may end, as a small object the loop asks (the shape of Ceres'
// IterationCallback and ensmallen's callbacks/timer_stop.hpp).
//
// The contract:
//  - check() is called serially, on the loop's thread, at two points: before every iteration
//    (BeforeIteration; the first time before iteration 0, once the starting reference is scored)
//    and after every iteration, once the observers have seen its record (AfterIteration). It
//    returns the reason to stop now, or nothing to go on. A rule that applies at one point only
//    returns nothing at the other.
//  - Rules are made anew for every run (every pipeline stage) by make_stop_rules (stop_rules.cpp)
//    and asked in the order made there; the first reason returned wins. At AfterIteration a
//    rule's reason replaces an observer's Stop; once a run is stopped no rule is asked again.
//  - A rule may keep state between calls (a stall rule remembers when z_best last fell): each
//    run has its own. It reads only the LoopState and what its constructor was given.
//  - The counters are those of the run the rule was made for (a pipeline stage counts from 0).
//
// A new rule is one small header rule_<name>.h here with its class, plus its #include and one
// line in make_stop_rules that adds it when its Budget field is set (a new field is read in the
// config's "stop" block, config.cpp; a new reason goes into StopReason, observer.h, with its name).
#include <cstdint>
#include <optional>

#include "framework/optimize/observer.h"

namespace lp {

enum class StopPoint { BeforeIteration, AfterIteration };

struct LoopState {
  StopPoint point = StopPoint::BeforeIteration;
  std::int64_t iterations = 0;   // iterations done
  std::int64_t evaluations = 0;  // objective evaluations, the starting reference's included
  double seconds = 0.0;          // since the run began, on the budget's clock (paused time excluded)
  double z_reference = 0.0;      // the reference's z now
  double z_best = 0.0;           // the lowest z seen in this run
};

class StopRule {
 public:
  virtual ~StopRule() = default;
  virtual std::optional<StopReason> check(const LoopState& state) = 0;
};

}  // namespace lp
