#include "framework/animate/periodic.h"

#include <Eigen/LU>

namespace lp {

Eigen::Matrix2d step_matrix_power(const OscillatorCoefficients& k, long long n) {
  Eigen::Matrix2d base;
  base << k.a, k.b, k.ap, k.bp;
  Eigen::Matrix2d out = Eigen::Matrix2d::Identity();
  for (; n > 0; n >>= 1) {
    if (n & 1) out = out * base;
    base = base * base;
  }
  return out;
}

OscillatorState periodic_start(const OscillatorCoefficients& k, const Eigen::Matrix2d& a_pow_n,
                               const std::vector<double>& p) {
  const std::size_t n = p.size();
  if (n == 0) return {};
  Oscillator rest(k, p[0]);
  for (std::size_t t = 1; t <= n; ++t) rest.step(p[t % n]);
  const Eigen::Vector2d sum(rest.displacement(), rest.velocity());
  const Eigen::Vector2d s0 = (Eigen::Matrix2d::Identity() - a_pow_n).partialPivLu().solve(sum);
  return {s0.x(), s0.y()};
}

}  // namespace lp
