#pragma once
// The Metropolis rule, the temperature schedule and the proposer wrapper that applies them, shared
// by simulated_annealing and local_search's "annealed" acceptance. The schedule's keys: `lightplan
// options strategy/simulated_annealing/schedule`.
#include <cstdint>
#include <span>

#include "framework/core/option_spec.h"
#include "framework/optimize/stochastic_loop.h"

namespace lp {

// exp(-delta / T) for delta > 0, 1 for delta <= 0, 0 for a worse move at T <= 0.
double metropolis_probability(double delta, double temperature);
// The acceptance rule: delta <= 0 always; else with probability exp(-delta / T), the uniform drawn
// from Stream(seed, iteration, 0, Purpose::Accept). T = 0 never accepts a worse move.
bool metropolis_accept(double delta, double temperature, std::uint64_t seed, std::int64_t iteration);

struct AnnealingSchedule {
  enum class Kind { Exponential, Linear } kind = Kind::Exponential;
  double t0 = 0.0;                  // 0: estimate from the first moves
  double cooling = 0.995;           // exponential: T_i = t0 * cooling^i
  std::int64_t length = 10000;      // linear: T_i = t0 * max(0, 1 - i / length)
  int warmup = 20;                  // iterations observed to estimate t0 (accepting greedily meanwhile)
  double initial_acceptance = 0.5;  // estimated t0 accepts the mean uphill move with this probability
  // T at iteration `i` counted from the end of the warm-up.
  double temperature(std::int64_t i) const;

  template <class V>
  void describe(V& v) {
    v.choice("type", kind, {{"exponential", Kind::Exponential}, {"linear", Kind::Linear}},
             "T_i = t0 x cooling^i, or T_i = t0 x max(0, 1 - i / length)");
    v.number("t0", t0, above(0), "starting temperature, in units of z",
             {.note = "leave it out to estimate it",
              .absent = "estimated over the warm-up: mean uphill delta / -ln(initial_acceptance)"});
    v.number("cooling", cooling, open_range(0, 1), "exponential: factor per iteration");
    v.integer("length", length, at_least(1), "linear: iterations until T reaches 0",
              {.unit = "iterations", .says_integer = false});
    v.integer("warmup", warmup, Range{1, 1'000'000},
              "iterations observed to estimate t0 (accepting greedily meanwhile)", {.unit = "iterations"});
    v.number("initial_acceptance", initial_acceptance, open_range(0, 1),
             "probability that the estimated t0 accepts the mean uphill move");
  }
};

// Wraps a move proposer with the Metropolis rule and the schedule (public for tests).
class AnnealingProposer final : public Proposer {
 public:
  AnnealingProposer(Proposer& moves, const AnnealingSchedule& schedule, std::uint64_t seed)
      : moves_(moves), schedule_(schedule), seed_(seed), t0_(schedule.t0) {}
  void prepare(const Pattern& reference, double z, const ReferenceState* state) override {
    moves_.prepare(reference, z, state);
  }
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override {
    moves_.propose(reference, iteration, k, out);
  }
  void observe(std::int64_t iteration, std::span<const double> z, double z_reference) override {
    moves_.observe(iteration, z, z_reference);
  }
  bool accept(double z_best, double z_reference, std::int64_t iteration) override;
  void fill_columns(std::int64_t, std::span<double> out) const override { out[0] = temperature_; }
  double t0() const { return t0_; }  // 0 until estimated

 private:
  Proposer& moves_;
  AnnealingSchedule schedule_;
  std::uint64_t seed_;
  double t0_;
  std::int64_t start_ = 0;  // iteration the schedule starts at (after the warm-up)
  double uphill_sum_ = 0.0;
  std::int64_t uphill_count_ = 0;
  double temperature_ = 0.0;  // of the last accept(); NaN during the warm-up
};

}  // namespace lp
