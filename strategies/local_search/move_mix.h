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
    // Measured on the four grey guides, seeds 1 and 2, at 10,000 to 60,000 iterations (RESULTS.md):
    // 100 iterations follow the noise of single large gains (the ramp lost to the fixed mix at
    // 30,000); a floor of 0.25 gained most at 30,000 but fell behind the fixed mix on the ramp
    // by 45,000, 0.1 lost on the ramp at 30,000; 0.5 was ahead of the fixed mix on every guide at
    // 2,000, 10,000, 30,000 and 60,000 (level on the ramp at 45,000, seed 1: +0.03%).
    int period = 200;    // iterations between updates
    double floor = 0.5;  // a kind's least share, relative to its weight at the mean gain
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
