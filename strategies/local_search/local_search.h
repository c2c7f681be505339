#pragma once
// Local search: every candidate changes one instance (or adds one), many candidates per
// iteration, scored incrementally; greedy or annealed acceptance, several non-overlapping
// improving moves accepted per iteration. Options and defaults are documented at the top of
// local_search.cpp.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/rng.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/simulated_annealing/simulated_annealing.h"

namespace lp {

enum class MoveKind { Add, Delete, Move, Rotate, Tilt, Scale, Shape };
inline constexpr int kMoveKinds = 7;
inline constexpr std::array<const char*, kMoveKinds> kMoveNames = {"add", "delete", "move", "rotate", "tilt", "scale", "shape"};

class LocalSearch final : public Strategy {
 public:
  struct Options {
    int candidates = 128;
    bool annealed = false;              // "acceptance": "greedy" | "annealed"
    AnnealingSchedule schedule;         // for "annealed"
    bool accept_disjoint = true;
    std::array<double, kMoveKinds> weights = {3.0, 1.0, 2.0, 1.0, 0.5, 2.0, 0.5};
    int initial_count = 0;
    int max_instances = 5000;
    double scale_min = 3.0, scale_max = 40.0;
    double move_sigma = 0.15;   // move: centre jitter, in units of the instance's scale
    double rotation_sigma = 20.0, tilt_sigma = 5.0, tilt_max = 30.0;
    double scale_sigma = 0.2;   // scale: multiplied by exp(scale_sigma N(0, 1))
    double lambda_cre = 0.3;    // add: tiles with mean R above it draw new instances

    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
    void validate(const std::string& source, const std::string& pointer) const;
  };

  explicit LocalSearch(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "local_search"; }
  int candidates() const override { return options_.candidates; }
  std::vector<std::string> columns() const override;  // "temperature" when annealed
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

// The move generator (public for tests).
class LocalMoveProposer final : public Proposer {
 public:
  LocalMoveProposer(const LocalSearch::Options& options, const Objective& objective, int shape_count, std::uint64_t seed);
  void prepare(const Pattern& reference, double z_reference, const ReferenceState* state) override;
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override;

  // The kind candidate k of `iteration` draws (its first random number).
  MoveKind kind_of(std::int64_t iteration, int k) const;
  // Cumulative add weights over the objective's residual tiles (empty: uniform over the frame).
  const std::vector<double>& add_weights() const { return add_cdf_; }

 private:
  Instance new_instance(Stream& rng, double x0, double y0, double x1, double y1) const;

  const LocalSearch::Options& o_;
  const Objective& objective_;
  int shape_count_;
  std::uint64_t seed_;
  std::array<double, kMoveKinds> kind_cdf_{};
  std::vector<double> add_cdf_;  // per residual tile
  const ResidualTiles* tiles_ = nullptr;
};

}  // namespace lp
