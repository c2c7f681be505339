#pragma once
// Stalled: the run is done because z has stopped improving. Before an iteration, it compares the
// lowest z seen now with the lowest seen at the start of the window, the last
// max(window_s, fraction x elapsed) seconds; an improvement of at most `threshold` of the older
// value ends the run (StopReason::Stalled, "converged (no improvement)").
//  - The window grows with the run because accepted moves thin out as a run goes on: a gap that
//    is a stall after 3 s is ordinary after 60 s. Its floor keeps a run from ending in its first
//    moments, before it has had a fair chance to improve.
//  - z_best, not the reference's z, so a strategy whose reference may worsen (annealing) is
//    judged by what it has found.
//  - It reads wall time, so make_stop_rules adds it only where the budget is already
//    time-bound (Budget::converge_applies()).
#include <algorithm>
#include <deque>
#include <utility>

#include "framework/optimize/stop_rule.h"

namespace lp {

class StalledRule final : public StopRule {
 public:
  StalledRule(double window_s, double fraction, double threshold)
      : window_s_(window_s), fraction_(fraction), threshold_(threshold) {}

  std::optional<StopReason> check(const LoopState& s) override {
    if (s.point != StopPoint::BeforeIteration) return std::nullopt;
    if (improvements_.empty() || s.z_best < improvements_.back().second)
      improvements_.emplace_back(s.seconds, s.z_best);
    const double start = s.seconds - std::max(window_s_, fraction_ * s.seconds);
    if (start < improvements_.front().first) return std::nullopt;  // the run is younger than its window
    // The start never moves back (t - max(W, F t) rises with t for F < 1), so what lies before
    // it is dropped, keeping the last improvement at or before it: z_best at the start.
    while (improvements_.size() > 1 && improvements_[1].first <= start) improvements_.pop_front();
    const double z_then = improvements_.front().second;
    if (z_then - s.z_best <= threshold_ * z_then) return StopReason::Stalled;
    return std::nullopt;
  }

 private:
  double window_s_, fraction_, threshold_;
  std::deque<std::pair<double, double>> improvements_;  // (seconds, z_best) whenever z_best fell
};

}  // namespace lp
