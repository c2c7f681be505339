#pragma once
// Small in-memory optimization problems for the loop and strategy suites: a soft Gaussian guide,
// an empty frame, an observer that keeps everything a run reports, one call that runs a strategy
// at a given thread count, and bit-exact comparisons for the determinism tests.
#include <cstdint>
#include <span>
#include <vector>

#include "framework/image/image.h"
#include "framework/optimize/observer.h"
#include "framework/optimize/strategy.h"
#include "framework/pattern/pattern.h"

namespace lp::test {

// 1 channel, w x h: exp(-d^2 / (2 (sigma w)^2)), d the distance from (centre_x w, h / 2).
Image soft_guide(int w, int h, double centre_x, double sigma);

// No instances yet; shapes named triangle, square, circle (the first three of builtin_shapes()).
Pattern empty_frame(int w, int h);

// Keeps every number a run reports, in order.
struct RunLog : Observer {
  std::vector<double> z_reference, z_all, columns, log_rows;
  std::vector<int> accepted, stages;
  std::vector<std::int64_t> iterations;
  std::vector<std::int32_t> stage_starts;
  Action on_iteration(const IterationRecord& r, const Pattern&) override;
  void on_stage(std::int32_t stage, std::int64_t) override { stage_starts.push_back(stage); }
  void on_log(std::int32_t, int, std::span<const double> v) override {
    log_rows.insert(log_rows.end(), v.begin(), v.end());
  }
};

struct StrategyRun {
  RunLog log;
  Pattern pattern;
  RunSummary summary;
};

// Runs `strategy` from empty_frame() on `guide` with builtin_shapes() and the mean absolute
// difference, on at most `threads` threads, for `iterations` iterations.
StrategyRun run_strategy(Strategy& strategy, const Image& guide, int threads, std::int64_t iterations,
                         std::uint64_t seed);
// The same within `budget`, on every core, with `extra` observers after the log.
StrategyRun run_strategy(Strategy& strategy, const Image& guide, const Budget& budget, std::uint64_t seed,
                         const Observers& extra = {});

bool same_bits(const std::vector<double>& a, const std::vector<double>& b);
// Same instances: centres and scales to the bit, rotations and shapes equal.
bool same_pattern(const Pattern& a, const Pattern& b);

}  // namespace lp::test
