#pragma once
// in_motion: the objective of the pattern the audience sees. z is a base objective (mean_abs,
// density) averaged over T frames of the looping motion `lightplan animate` plays, sampled over
// the loop: {"objective": {"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 8,
// "loop": 150}}; options: `lightplan options objective/in_motion`, docs/animation.md.
//
// The motion is the config's "animation" block with its seed (the defaults without one), over a
// loop of `loop` frames, moving by identity (identity_motion.h): groups from the guide's light
// (guide_groups.h, as optimize stores them), an instance's pose a function of itself. So a change
// is posed instance by instance in each sampled frame and scored incrementally by the base
// against that frame's reference state: exact like the base (bit-identical to evaluate()), T times
// its memory and about T times its cost. A base with exact sums (mean_abs, density) is summed over
// the frames in its integers and divided once, so z does not depend on the order of summing and a
// change without effect in every frame scores exactly the reference's z. With "rest_weight" w > 0 the pattern at rest
// (unposed) is one more state, scored w of z: the sway alone trades thin parts (and with them visible motion) for
// fewer, larger instances; the weight keeps the drawing's thin parts in play. The frames are the ones animate renders
// at those times, bit for bit (tests/in_motion_objective_test.cpp). With "motion_weight" mu > 0 z
// also prices stillness: mu x max(0, motion_floor - m), m the mean over the T frames of the
// fraction of pixels that change from t_k to t_k + 1, as animate measures it (visible_motion_term.h). A pattern without
// instance ids moves by index, where a removal moves every later instance: its changes are scored by full evaluation.
//
// The cell heuristics read the base's difference image of the still pattern, and local_search's
// residual tiles are the first sampled frame's. Lower bound: the base's, since every frame is a
// binary render; quality reference: the drift estimate z_est (docs/animation.md, "How close a
// moving pattern can get").
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/animate/identity_motion.h"
#include "framework/animate/visible_motion_term.h"
#include "framework/core/option_spec.h"
#include "framework/objective/objective.h"
#include "framework/objective/objective_registry.h"

namespace lp {

namespace in_motion_detail {
struct FrameApplyScratch;
struct InMotionScratch;
struct InMotionState;
}  // namespace in_motion_detail

class InMotionObjective final : public Objective {
 public:
  enum class Sampling { Even, Stratified };
  struct Options {
    Json base = Json{{"type", kDefaultObjective}};
    int frames = 8;        // T
    long long loop = 150;  // the sequence animate plays, frames
    Sampling sampling = Sampling::Even;
    double rest_weight = 0.0;    // w: z = (1 - w) mean over the T frames + w z of the pattern at rest
    double motion_weight = 0.0;  // mu: z += mu x max(0, motion_floor - the frames' visible motion)
    double motion_floor = 1.0;
    template <class V>
    void describe(V& v) {
      v.custom({.key = "base",
                .type = OptionType::Object,
                .default_value = base,
                .help = "the objective each frame is scored by: {\"type\": \"mean_abs\" | \"density\", ...}"},
               [&](const Json& b, const OptionAt& at) {
                 const ObjectiveConfig c = read_objective(b, at.source(), at.pointer());
                 if (c.type == "in_motion")
                   at.fail("must be an objective of one frame (mean_abs, density), not in_motion");
                 base = b;
               });
      v.integer("frames", frames, Range{1, 1024},
                "T: frames of the loop the pattern is scored in, at most the loop's length", {.unit = "frames"});
      v.integer("loop", loop, Range{1, 100000}, "the length of the looping sequence `lightplan animate --frames` plays",
                {.unit = "frames"});
      v.choice(
          "sampling", sampling, {{"even", Sampling::Even}, {"stratified", Sampling::Stratified}},
          "\"even\": frames k loop / T; \"stratified\": one frame drawn from each of the T equal spans of the loop");
      v.number("rest_weight", rest_weight, Range{0.0, 0.95},
               "w: z = (1 - w) x the T frames' mean + w x the pattern's z at rest (no sway); above 0 it keeps the thin "
               "parts the sway alone gives up, and with them the visible motion (docs/animation.md)");
      v.number("motion_weight", motion_weight, Range{0.0, 1000.0},
               "mu: z += mu x max(0, motion_floor - m), m the mean fraction of pixels whose coverage changes from "
               "each sampled frame to the next (animate's motion_frame); above 0 it keeps the visible motion the "
               "frames alone trade for fidelity (docs/animation.md)");
      v.number("motion_floor", motion_floor, Range{0.0, 1.0},
               "the visible motion (fraction of pixels a frame changes) above which motion_weight costs nothing: about "
               "1.0-1.1 x the still pattern's; 1: a linear price on stillness, which buys flicker");
    }
    // T at most the loop: every command that reads the block refuses it, not only optimize.
    void validate(const std::string& source, const std::string& pointer) const;
  };

  // The registry's maker: the motion comes from config.animation and config.seed.
  static std::unique_ptr<Objective> make(const Image& guide, ShapeSet shapes, const Options& o,
                                         const ObjectiveConfig& config);
  // The base's block, for the registry's checks of the render (frame_objective).
  static std::vector<ObjectiveConfig> nested_objectives(const ObjectiveConfig& config);
  InMotionObjective(std::unique_ptr<Objective> base, const MotionGroups& groups, const AnimationOptions& motion,
                    long long loop, std::vector<long long> times, double rest_weight = 0.0,
                    std::shared_ptr<const VisibleMotionTerm> motion_term = nullptr);

  std::string name() const override { return "in_motion"; }
  // T x the base's divisor where z is exactly the frames' integer sum over it (exact sums, no
  // rest weight, no motion term, a divisor below 2^53 so every sum has its own quotient): the run file then stores
  // the z columns as those integers; else 0 (float64 columns).
  double z_divisor() const override;
  int width() const override { return base_->width(); }
  int height() const override { return base_->height(); }
  std::unique_ptr<ObjectiveScratch> make_scratch() const override;
  using Objective::evaluate;
  double evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const override;
  // The base's z_LB: proven for any motion, since every frame is a binary render.
  double lower_bound() const override { return base_->lower_bound(); }
  // "z_est", an estimate of how close the moving pattern can get (motion_drift_estimate.h): the
  // base's reference (z_LB, or density's z_ht) plus the drift cost its groups' sway adds to it.
  // Not a bound: z / z_est below 1 is possible. Computed once, on first use.
  QualityReference quality_reference() const override;

  bool supports_changes() const override { return base_->supports_changes(); }
  std::unique_ptr<ReferenceState> make_reference(const Pattern& reference, ObjectiveScratch& scratch) const override;
  double evaluate_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                         ObjectiveScratch& scratch, Footprint* touched = nullptr) const override;
  void apply_change(ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                    ObjectiveScratch& scratch) const override;
  // The frames' sums add; the motion term's hinge does not: two changes that each lift the loop's
  // motion to the floor are worth one floor together, not two.
  bool disjoint_changes_add() const override { return !term_ && base_->disjoint_changes_add(); }

  bool has_residual() const override { return base_->has_residual(); }
  void cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor, ObjectiveScratch& scratch,
                    CellIndices& out) const override;
  const ResidualTiles* residual_tiles(const ReferenceState& state) const override;

  const Objective& base() const { return *base_; }
  const IdentityMotion& motion() const { return motion_; }
  // The sampled frames, ascending in [0, loop).
  const std::vector<long long>& times() const { return times_; }
  // `pattern` posed at times()[k], as animate renders it (ids: Pattern::has_ids, else the index).
  void pose(const Pattern& pattern, std::size_t k, Pattern& out) const;
  // Each frame's z of `pattern` (evaluate() is their mean when rest_weight() is 0).
  std::vector<double> frame_z(const Pattern& pattern) const;
  double rest_weight() const { return rest_weight_; }
  // The visible-motion term (null: motion_weight 0).
  const VisibleMotionTerm* motion_term() const { return term_.get(); }
  // Each sampled frame's follower, (times()[k] + 1) mod loop.
  long long next_time(std::size_t k) const { return (times_[k] + 1) % motion_.period(); }
  // Each pair's visible motion (t_k to t_k + 1), as animate writes /animation/motion_frame at t_k + 1
  // (empty without a motion term: it counts with the term's shapes).
  std::vector<double> pair_motion(const Pattern& pattern) const;

 private:
  // `out` must hold a copy of `change`: only the posed fields are written.
  void pose_change(const ChangeSet& change, long long t, ChangeSet& out,
                   const std::vector<IdentityMotion::Rows>& rows) const;
  void pose_sampled(const in_motion_detail::InMotionState& st, const ChangeSet& change, std::size_t k, ChangeSet& out,
                    const std::vector<IdentityMotion::Rows>& rows) const;
  // change_keys() and their table rows into s.keys and s.rows.
  void change_rows(const in_motion_detail::InMotionState& st, const Pattern& reference, const ChangeSet& change,
                   in_motion_detail::InMotionScratch& s) const;
  // Each instance's motion key (its id, else its index).
  void keys_of(const Pattern& pattern, std::vector<MotionKey>& keys) const;
  void pose_at(const Pattern& pattern, const std::vector<MotionKey>& keys, long long t, Pattern& out) const;
  in_motion_detail::FrameApplyScratch& frame_scratch(ReferenceState& state) const;
  QualityReference drift_estimate() const;
  // The frames' mean from their sums: the base's integers (exact_), else its z.
  double frames_mean(std::int64_t sum, double z_sum) const;
  double frames_mean(const in_motion_detail::InMotionState& st) const;
  // z from the frames' mean and the pattern's z at rest (ignored when rest_weight_ is 0).
  double blend(double mean, double rest_z) const;
  // blend() plus the motion term's penalty for the pairs' summed changed pixels (none without a term).
  double with_motion(double blended, std::int64_t changed_sum) const;
  std::int64_t changed_sum(const in_motion_detail::InMotionState& st) const;

  std::unique_ptr<Objective> base_;
  MotionGroups groups_;
  IdentityMotion motion_;
  std::vector<long long> times_;
  double rest_weight_ = 0.0;
  std::shared_ptr<const VisibleMotionTerm> term_;
  bool exact_ = false;        // the frames summed as the base's integer sums (Objective::exact_sums)
  double sum_divisor_ = 1.0;  // what the frames' sum is divided by: T x the base's divisor, or T
  mutable std::once_flag estimate_once_;
  mutable QualityReference estimate_;
};

// The frames' sample times for T frames of a loop of n.
std::vector<long long> in_motion_times(int frames, long long loop, InMotionObjective::Sampling sampling,
                                       std::uint64_t seed);

// The objective one frame is scored by: in_motion's base, any other objective itself (animate
// scores each frame it renders by it).
ObjectiveConfig frame_objective(const ObjectiveConfig& config);

}  // namespace lp
