#include "strategies/local_search/move_mix.h"

namespace lp {

MoveMix::MoveMix(const std::array<double, kMixKinds>& weights, Settings s) : weights_(weights), s_(s) {
  set_cdf(weights_);
}

void MoveMix::set_cdf(const std::array<double, kMixKinds>& w) {
  double run = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) cdf_[i] = run += w[i];
}

void MoveMix::record(int kind, double gain) {
  gain_[static_cast<std::size_t>(kind)] += gain;
  ++count_[static_cast<std::size_t>(kind)];
}

void MoveMix::end_iteration(std::int64_t iteration) {
  if (!s_.adaptive || (iteration + 1) % s_.period != 0) return;
  double total = 0.0;
  std::int64_t n = 0;
  for (std::size_t i = 0; i < gain_.size(); ++i) total += gain_[i], n += count_[i];
  if (total > 0.0 && n > 0) {
    // A kind not drawn over the window (weight 0, or by chance) keeps the floor's share.
    const double mean = total / static_cast<double>(n);
    std::array<double, kMixKinds> w{};
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double g = count_[i] > 0 ? gain_[i] / static_cast<double>(count_[i]) : 0.0;
      w[i] = weights_[i] * (s_.floor + g / mean);
    }
    set_cdf(w);
  }
  // Each window starts afresh: carrying 3/4 of the last one over was level at 30,000 iterations
  // and slower to follow at 2,000 (RESULTS.md).
  gain_ = {};
  count_ = {};
}

}  // namespace lp
