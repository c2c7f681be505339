#include "strategies/common/annealing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/core/rng.h"

namespace lp {

double metropolis_probability(double delta, double temperature) {
  if (delta <= 0.0) return 1.0;
  if (!(temperature > 0.0)) return 0.0;
  return std::exp(-delta / temperature);
}

bool metropolis_accept(double delta, double temperature, std::uint64_t seed, std::int64_t iteration) {
  if (delta <= 0.0) return true;
  if (!(temperature > 0.0)) return false;
  Stream rng(seed, static_cast<std::uint64_t>(iteration), 0, Purpose::Accept);
  return rng.uniform() < metropolis_probability(delta, temperature);
}

double AnnealingSchedule::temperature(std::int64_t i) const {
  if (kind == Kind::Linear) return t0 * std::max(0.0, 1.0 - static_cast<double>(i) / static_cast<double>(length));
  return t0 * std::pow(cooling, static_cast<double>(i));
}

bool AnnealingProposer::accept(double z_best, double z_reference, std::int64_t iteration) {
  const double delta = z_best - z_reference;
  if (t0_ <= 0.0) {
    if (delta > 0.0) uphill_sum_ += delta, ++uphill_count_;
    if (iteration + 1 >= schedule_.warmup && uphill_count_ > 0) {
      t0_ = (uphill_sum_ / static_cast<double>(uphill_count_)) / -std::log(schedule_.initial_acceptance);
      start_ = iteration + 1;
    }
    temperature_ = std::numeric_limits<double>::quiet_NaN();
    return delta <= 0.0;
  }
  AnnealingSchedule s = schedule_;
  s.t0 = t0_;
  temperature_ = s.temperature(iteration - start_);
  return metropolis_accept(delta, temperature_, seed_, iteration);
}

}  // namespace lp
