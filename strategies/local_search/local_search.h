#pragma once
// Local search: every candidate changes one instance (or adds one), many candidates per
// iteration, scored incrementally; greedy or annealed acceptance, several non-overlapping
// improving moves accepted per iteration. Options: the describe()s below (`lightplan options
// strategy/local_search`).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/rng.h"
#include "framework/optimize/stochastic_loop.h"
#include "framework/optimize/strategy.h"
#include "strategies/common/annealing.h"
#include "strategies/local_search/guide_start.h"
#include "strategies/local_search/move_mix.h"

namespace lp {

enum class MoveKind { Add, Delete, Move, Rotate, Tilt, Scale, Shape };
inline constexpr int kMoveKinds = kMixKinds;
inline constexpr std::array<const char*, kMoveKinds> kMoveNames = {"add",  "delete", "move", "rotate",
                                                                   "tilt", "scale",  "shape"};

class LocalMoveProposer;

class LocalSearch final : public Strategy {
 public:
  // Relative weights of the move kinds, in MoveKind order.
  struct MoveWeights {
    std::array<double, kMoveKinds> w = {3.0, 1.0, 2.0, 1.0, 0.5, 2.0, 0.5};
    template <class V>
    void describe(V& v) {
      static constexpr std::array<const char*, kMoveKinds> help = {
          "a new instance in a residual tile drawn by p_cre",
          "an instance, uniform",
          "its centre by normal(0, move_sigma x scale)",
          "its rotation about z by normal(0, rotation_sigma)",
          "its rotations about x and y by normal(0, tilt_sigma)",
          "its scale times exp(normal(0, scale_sigma))",
          "another of the shapes, uniform"};
      for (std::size_t i = 0; i < w.size(); ++i)
        v.number(kMoveNames[i], w[i], Range{0, 1e6}, help[i], {.refusal = "must be a weight in [0, 1e6]"});
    }
  };
  struct Options {
    enum class Acceptance { Greedy, Annealed } acceptance = Acceptance::Greedy;
    int candidates = 128;
    AnnealingSchedule schedule;  // for "annealed"
    bool accept_disjoint = true;
    // Greedy runs score candidates with Objective::screen_change: the same path bit for bit, but a
    // candidate the objective proves no better than the reference is not scored in full.
    bool screen = true;
    // Where an empty run starts when the objective blurs (guide_start.h); "empty" otherwise.
    enum class Start { Empty, Guide } start = Start::Guide;
    MoveWeights moves;
    // How the move kinds' shares follow the run where the objective blurs (move_mix.h); "fixed"
    // (the weights as given) always where pixels are scored unblurred.
    enum class Mix { Fixed, Adaptive } mix = Mix::Adaptive;
    // Where the objective blurs, the share of scale moves that split an instance in two. All of
    // them: of shares 0, 0.25, 0.5, 0.75 and 1, 1 had the lowest z at 60,000 iterations on five of
    // the eight grey runs (four guides, two seeds; the others within 1.3% of the best, no other
    // share best on more than two) and at 10 s, against none, on all eight; it trails at 2,000 on
    // rooftop, seed 2 (RESULTS.md, 2026-12-25).
    double split = 1.0;
    int initial_count = 0;
    int max_instances = 0;  // 0: instance_cap()
    // 0: by the objective (scale_range()). On a guide scored pixel for pixel what is left is at
    // edges and thin lines, which smaller instances follow (the bundled black-and-white guide: 1.19
    // z_LB at [3, 40] after 10 s, 1.06-1.09 at [1.5, 20]); where the render is blurred, instances
    // below 3 px cannot be told apart and only cost more moves.
    double scale_min = 0.0, scale_max = 0.0;
    double move_sigma = 0.15;  // move: centre jitter, in units of the instance's scale
    double rotation_sigma = 20.0, tilt_sigma = 5.0, tilt_max = 30.0;
    double scale_sigma = 0.2;  // scale: multiplied by exp(scale_sigma N(0, 1))
    double lambda_cre = 0.3;   // add: tiles with mean R above it draw new instances

    bool annealed() const { return acceptance == Acceptance::Annealed; }
    // The scales a run uses, [min, max] pixels: the options' where set; where 0, [1.5, 20] on an
    // objective that scores the render pixel for pixel (it has a z_LB: mean_abs, or density on a
    // black-and-white guide) and [3, 40] on one that blurs it (density on a guide with grey).
    std::array<double, 2> scale_range(const Objective& objective) const;
    // max_instances, or for 0 one per 16 render pixels (at least 5000): a grey dithered with the
    // smallest instances (scale 3, about 5 pixels) takes one per ~10 pixels at half grey.
    int instance_cap(int width, int height) const;
    const std::array<double, kMoveKinds>& weights() const { return moves.w; }

    template <class V>
    void describe(V& v) {
      v.integer("candidates", candidates, Range{1, 65536},
                "K, one-instance moves proposed per iteration, each scored incrementally");
      v.choice("acceptance", acceptance, {{"greedy", Acceptance::Greedy}, {"annealed", Acceptance::Annealed}},
               "greedy: the best move if it lowers z; annealed: the Metropolis rule on `schedule` (the run returns the "
               "best seen)");
      v.object("schedule", schedule,
               "the temperature of annealed acceptance, as simulated_annealing's schedule (unused when greedy)");
      v.boolean(
          "accept_disjoint", accept_disjoint,
          "also take every other improving move whose pixels and instances meet no taken move's, in order of z then k",
          {.note = "under in_motion's motion term, whose hinge makes moves' gains not add, each is scored again "
                   "after the moves taken before it and taken only if it still lowers z"});
      v.boolean("screen", screen,
                "greedy: where the objective can bound a move's z from below for less than scoring it (density), "
                "skip scoring the moves whose bound shows they cannot lower z; the run's path is the same bit for "
                "bit, only rejected candidates' recorded z are then those bounds",
                {.note = "unused when annealed"});
      v.choice("start", start, {{"guide", Start::Guide}, {"empty", Start::Empty}},
               "an empty pattern's start where the objective blurs (no z_LB): \"guide\" places instances at "
               "once, as many in each area as its grey asks for (error-diffused over cells of one scale_min "
               "instance's area), relaxed into blue noise whose density follows the guide and each sized to light "
               "its own cell as grey as the guide; \"empty\" starts from nothing (always, where pixels are scored "
               "unblurred)",
               {.note = "initial_count > 0 starts from that many random instances instead"});
      v.object("moves", moves, "relative weights of the move kinds (each >= 0, not all 0)");
      v.number("split", split, Range{0, 1},
               "where the objective blurs (no z_LB), the share of scale moves that instead split the instance into "
               "two of half its area each, 0.7 x its scale apart on a random axis (none past max_instances)",
               {.refusal = "must be a share in [0, 1]"});
      v.choice("mix", mix, {{"adaptive", Mix::Adaptive}, {"fixed", Mix::Fixed}},
               "where the objective blurs (no z_LB), \"adaptive\": every 1,000 iterations each kind's share becomes "
               "its weight x (0.1 + the mean z its proposals gained over those iterations / all proposals' mean "
               "gain); \"fixed\": the weights as given (always, where pixels are scored unblurred)");
      v.integer("initial_count", initial_count, Range{0, 1'000'000},
                "instances of the random starting pattern (when starting empty)");
      v.integer("max_instances", max_instances, Range{0, 1'000'000}, "no add beyond this many instances",
                {.note = "0: one per 16 pixels of the render, at least 5000"});
      v.number(
          "scale_min", scale_min, at_least(0),
          "smallest scale of a new instance (log-uniform), and the scale move's clamp",
          {.unit = "pixels", .note = "0: 1.5 where the objective scores pixels unblurred (it has a z_LB), else 3"});
      v.number(
          "scale_max", scale_max, at_least(0), "largest scale of a new instance, and the clamp; >= scale_min",
          {.unit = "pixels", .note = "0: 20 where the objective scores pixels unblurred (it has a z_LB), else 40"});
      v.number("move_sigma", move_sigma, at_least(0), "move: centre jitter per axis, in units of the instance's scale");
      v.number("rotation_sigma", rotation_sigma, at_least(0), "rotate: normal jitter of the rotation about z",
               {.unit = "degrees"});
      v.number("tilt_sigma", tilt_sigma, at_least(0), "tilt: normal jitter of the rotations about x and y",
               {.unit = "degrees"});
      v.number("tilt_max", tilt_max, closed_open(0, 90), "tilts stay within [-tilt_max, tilt_max] (0: flat)",
               {.unit = "degrees"});
      v.number("scale_sigma", scale_sigma, at_least(0), "scale: multiplied by exp(scale_sigma N(0, 1))");
      v.number("lambda_cre", lambda_cre, closed_open(0, 1),
               "add: residual tiles with mean R = g > lambda_cre draw new instances");
    }
    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
    // The rules between keys (a positive weight, initial_count, scales).
    void validate(const std::string& source, const std::string& pointer) const;
  };

  explicit LocalSearch(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "local_search"; }
  int candidates() const override { return options_.candidates; }
  std::vector<std::string> columns() const override;  // "temperature" when annealed
  const Options& options() const { return options_; }
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  GuideStartSettings guide_start_settings(const LocalMoveProposer& moves) const;
  Options options_;
};

// The move generator (public for tests).
class LocalMoveProposer final : public Proposer {
 public:
  LocalMoveProposer(const LocalSearch::Options& options, const Objective& objective, int shape_count,
                    std::uint64_t seed);
  void prepare(const Pattern& reference, double z_reference, const ReferenceState* state) override;
  void begin_iteration(const Pattern& reference, std::int64_t iteration, int candidates) override;
  void observe(std::int64_t iteration, std::span<const double> z, double z_reference) override;
  void propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const override;

  // The kind candidate k of `iteration` draws (its first random number).
  MoveKind kind_of(std::int64_t iteration, int k) const;
  // The scales new instances and the scale move keep to (Options::scale_range).
  const std::array<double, 2>& scales() const { return scales_; }
  // Cumulative add weights over the objective's residual tiles (empty: uniform over the frame).
  const std::vector<double>& add_weights() const { return add_cdf_; }
  // No add beyond this many instances (Options::instance_cap at the objective's render size).
  int instance_cap() const { return cap_; }

 private:
  Instance new_instance(Stream& rng, double x0, double y0, double x1, double y1) const;
  MoveKind draw_kind(Stream& rng) const;  // a proposal's first draw, from the mix's shares
  // The scale move's split: `in` becomes one of two instances of half its area (the other added to
  // `out`); false, nothing changed, where half its area is below the smallest scale.
  bool split_in_two(Stream& rng, Instance& in, double w, double h, ChangeSet& out) const;

  const LocalSearch::Options& o_;
  const Objective& objective_;
  int shape_count_;
  int cap_;
  std::array<double, 2> scales_;
  std::uint64_t seed_;
  MoveMix mix_;
  double split_;                 // Options::split where the objective blurs, else 0
  std::vector<double> add_cdf_;  // per residual tile
  const ResidualTiles* tiles_ = nullptr;
  // The kind each candidate of iteration drawn_at_ drew (-1: not proposed yet), written by
  // propose() (each slot by its own task) so that observe(), the loop's serial step, need not
  // draw them all again (kind_of(): 128 streams an iteration; keeping them gave +3-4% iterations
  // in a grey run's 10 s, RESULTS.md 2026-12-25).
  mutable std::vector<std::int8_t> drawn_;
  std::int64_t drawn_at_ = -1;
};

}  // namespace lp
