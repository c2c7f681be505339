#pragma once
// local_search's mix of move kinds, learned as the run goes ("mix": "adaptive"). Late in a grey
// run most kinds almost never improve z (adds 0.06% of proposals, moves 0.7%: RESULTS.md,
// 2026-12-24, "local_search starts from the guide"), so a fixed mix spends most candidates on
// kinds that do not pay. Every `period` iterations each kind's share becomes its weight times the
// mean gain its proposals found over that window (relative to all proposals' mean gain) plus a
// floor that keeps every kind sampled. What it learns is the candidates' z, which has the same
// bits at any thread count, so the mix, and the run, do too.
#include <array>
#include <cstdint>

namespace lp {

inline constexpr int kMixKinds = 7;  // MoveKind's count (local_search.h)

class MoveMix {
 public:
  struct Settings {
    bool adaptive = false;
    // Measured on the four grey guides at 2,000 to 60,000 iterations (RESULTS.md, 2026-12-24 and
    // 2026-12-25). Late in a run almost only moves and rotations still improve (scale about 1/10 as
    // often, adds 1 improving proposal in 200,000), so the floor decides how much of the run is
    // spent on kinds that do not pay; a low floor needs a window long enough for the rare gains to
    // be counted, not guessed: over 200 iterations a floor of 0.1 lost on the ramp at 30,000 and
    // 0.5 was best, over 1,000 iterations 0.1 beat 0.5 over 200 on every guide at 10,000, 30,000
    // and 60,000 (seeds 1-3, mean) in 15-20% less time (fewer of the large adds); 0.05 and 2,000
    // iterations were no better.
    int period = 1000;   // iterations between updates
    double floor = 0.1;  // a kind's least share, relative to its weight at the mean gain
  };
  MoveMix(const std::array<double, kMixKinds>& weights, Settings s);

  // Cumulative weights in kind order (the last is the total): what a proposal's first draw picks from.
  const std::array<double, kMixKinds>& cdf() const { return cdf_; }
  // One proposal of `kind` that lowered z by `gain` (0 where it did not).
  void record(int kind, double gain);
  // After each iteration's records: every `period` iterations the shares follow the gains.
  void end_iteration(std::int64_t iteration);

 private:
  void set_cdf(const std::array<double, kMixKinds>& w);

  std::array<double, kMixKinds> weights_;
  Settings s_;
  std::array<double, kMixKinds> cdf_{};
  std::array<double, kMixKinds> gain_{};
  std::array<std::int64_t, kMixKinds> count_{};
};

}  // namespace lp
