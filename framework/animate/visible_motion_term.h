#pragma once
// in_motion's visible-motion term (in_motion_objective.h, "motion_weight"): what animate writes as
// /animation/motion_frame, the fraction of pixels whose binary coverage differs between a frame
// and the next, kept exact and incremental for each sampled frame t_k and its follower t_k + 1.
//
// in_motion alone buys fidelity with stillness (benchmarks/RESULTS.md, "Visible motion under
// mean_abs"): it removes moving edges. The term is a soft floor on the motion: with m the mean of
// the T pairs' fractions, z gains mu x max(0, floor - m). It is never negative, so the base's z_LB
// stays a bound; with floor 1 (the default) it is a linear price mu on stillness, with a floor
// below the pattern's motion it costs nothing until the motion falls under the floor.
//
// Each pair keeps both frames' coverage counts as integers; a change is posed in both frames, its
// spans (instance_spans.h) added to a small delta grid over their bounds, and the pixels there
// compared before and after: the count of differing pixels changes by an exact integer.
// evaluate() counts from render_mask(), as animate does, so the tests hold both ways to one bit.
#include <cstdint>
#include <vector>

#include "framework/objective/change_set.h"
#include "framework/objective/instance_spans.h"
#include "framework/objective/objective.h"
#include "framework/render/raster.h"
#include "framework/shape/shape.h"

namespace lp {

// One sampled frame and its follower.
struct VisibleMotionPair {
  std::vector<std::int32_t> now, next;  // instances covering each pixel, row-major
  std::int64_t changed = 0;             // pixels covered in exactly one of the two frames
};

// One thread's working memory for a change of one pair.
struct VisibleMotionScratch {
  RasterScratch raster;
  std::vector<PixelSpan> spans;
  std::vector<int> sign;                    // +1 arriving, -1 leaving, per span
  std::vector<std::int32_t> d_now, d_next;  // the change's count deltas over its bounds
};

class VisibleMotionTerm {
 public:
  VisibleMotionTerm(ShapeSet shapes, int width, int height, double weight, double floor);
  // The two coverage planes of each of `pairs` pairs, for the memory budget.
  static std::uint64_t plane_bytes(std::size_t pairs, int width, int height);

  double weight() const { return weight_; }
  double floor() const { return floor_; }
  // Pixels whose coverage differs between two posed patterns, from their masks as animate renders them.
  std::int64_t changed_pixels(const Pattern& now, const Pattern& next, RasterScratch& raster) const;
  // A pair's planes and count from its two posed patterns.
  void build(const Pattern& now, const Pattern& next, VisibleMotionPair& out, VisibleMotionScratch& s) const;
  // How much `pair.changed` moves when the change posed in each frame (`now_change` against the
  // reference posed `now_ref`, the same for next) is applied; `touched` united with its bounds.
  std::int64_t change_delta(const VisibleMotionPair& pair, const Pattern& now_ref, const ChangeSet& now_change,
                            const Pattern& next_ref, const ChangeSet& next_change, VisibleMotionScratch& s,
                            Footprint* touched) const;
  // The same, and the planes and count moved with it.
  void apply(VisibleMotionPair& pair, const Pattern& now_ref, const ChangeSet& now_change, const Pattern& next_ref,
             const ChangeSet& next_change, VisibleMotionScratch& s) const;

  // One pair's fraction, as animate writes it: changed / pixels.
  double fraction(std::int64_t changed) const { return static_cast<double>(changed) / static_cast<double>(pixels_); }
  // What z gains for the pairs' summed count: one formula for every way in.
  double penalty(std::int64_t changed_sum, std::size_t pairs) const;

 private:
  // Fills s.d_now / s.d_next over the change's bounds in both frames; returns the bounds.
  Footprint deltas(const Pattern& now_ref, const ChangeSet& now_change, const Pattern& next_ref,
                   const ChangeSet& next_change, VisibleMotionScratch& s) const;

  ShapeSet shapes_;
  int width_ = 0, height_ = 0;
  std::int64_t pixels_ = 0;
  double weight_ = 0.0, floor_ = 1.0;
};

}  // namespace lp
