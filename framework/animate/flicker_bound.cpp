#include "framework/animate/flicker_bound.h"

#include <cstdlib>

namespace lp {

MaskChange mask_change(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                       const std::vector<std::int32_t>* weights, double divisor) {
  std::int64_t changed = 0, sum = 0;  // exact: at most N x U
  if (weights) {
    const std::int32_t* w = weights->data();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::int64_t d = a[i] != b[i];
      changed += d;
      sum += d * std::abs(w[i]);
    }
  } else {
    for (std::size_t i = 0; i < a.size(); ++i) changed += a[i] != b[i];
  }
  MaskChange c;
  if (!a.empty()) c.fraction = static_cast<double>(changed) / static_cast<double>(a.size());
  if (weights) c.flicker = static_cast<double>(sum) / divisor;
  return c;
}

std::optional<double> flicker_bound(const std::vector<double>& flicker, double z_lb) {
  if (flicker.empty()) return std::nullopt;
  double sum = 0.0;
  for (double f : flicker) {
    if (!(f == f)) return std::nullopt;
    sum += f;
  }
  return z_lb + 0.5 * sum / static_cast<double>(flicker.size());
}

}  // namespace lp
