#pragma once
// mean_abs: the paper's goal function z = sum |V(I) - V(I')| / N for a binary white-on-black
// render I' (the default objective, {"objective": {"type": "mean_abs"}}).
//
// Since I' is 0 or 1, |G - M| = G where M = 0 and 1 - G where M = 1, so
//   z = (sum G + sum over covered pixels of (1 - 2G)) / N,
// in integer guide units (guide_units.h). evaluate() never builds the image: it walks the spans
// the instances cover and adds w = U - 2G for each pixel not yet covered in this evaluation (a
// per-pixel epoch stamp makes overlaps count once). The reference state is a per-pixel count of
// the instances covering it and per-row prefix sums of w (mean_abs_state.h); a change is scored
// from the runs whose count it alters (change_runs.h), nearly all by two reads of a prefix sum.
// z_LB = mean min(G, 1 - G). R = G - I'.
#include <cstdint>
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/render/raster.h"
#include "framework/shape/shape.h"

namespace lp {

// Not final: density on a guide crisp everywhere is this objective under its own name (density.cpp).
class MeanAbsDifference : public Objective {
 public:
  struct Options {  // none: the paper's z has no parameter
    template <class V>
    void describe(V&) {}
  };

  // `guide` is 1-channel at the render size; `shapes` are indexed by Instance::shape.
  MeanAbsDifference(const Image& guide, ShapeSet shapes);
  MeanAbsDifference(const Image& guide, ShapeSet shapes, const Options&)
      : MeanAbsDifference(guide, std::move(shapes)) {}

  std::string name() const override { return "mean_abs"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::unique_ptr<ObjectiveScratch> make_scratch() const override;
  using Objective::evaluate;
  double evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const override;
  double lower_bound() const override;
  double z_divisor() const override;
  bool exact_sums() const override { return true; }
  std::int64_t evaluate_sum(const Pattern& pattern, ObjectiveScratch& scratch) const override;
  std::int64_t reference_sum(const ReferenceState& state) const override;
  std::int64_t evaluate_change_sum(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                                   ObjectiveScratch& scratch, Footprint* touched = nullptr) const override;

  bool supports_changes() const override { return true; }
  std::unique_ptr<ReferenceState> make_reference(const Pattern& reference, ObjectiveScratch& scratch) const override;
  double evaluate_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                         ObjectiveScratch& scratch, Footprint* touched = nullptr) const override;
  void apply_change(ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                    ObjectiveScratch& scratch) const override;

  bool has_residual() const override { return true; }
  void cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor, ObjectiveScratch& scratch,
                    CellIndices& out) const override;
  const ResidualTiles* residual_tiles(const ReferenceState& state) const override;

  const ShapeSet& shapes() const { return shapes_; }
  const Image& guide() const { return guide_; }
  // The guide in units of 1 / kGuideUnit, one value per pixel.
  const std::vector<std::int32_t>& guide_units() const { return guide_units_; }
  // z for the numerator sum G + sum of covered w (in units), as evaluate() computes it.
  double z_of(std::int64_t numerator) const;
  // w = U - 2G per pixel (row-major, then padding): covering pixel p adds w to the numerator, so a
  // pixel that turns on or off between two frames costs those two frames |w| more than the better
  // of its two values would (the flicker bound, framework/animate/flicker_bound.h).
  const std::vector<std::int32_t>& pixel_weights() const { return weight_; }
  const std::vector<std::int32_t>* binary_pixel_weights() const override { return &weight_; }

 private:
  Image guide_;
  ShapeSet shapes_;
  std::vector<std::int32_t> guide_units_;
  std::vector<std::int32_t> weight_;  // U - 2G per pixel, padded
  std::int64_t sum_guide_ = 0;
  double lower_bound_ = 0.0;
  int width_ = 0, height_ = 0;
};

// Renders the binary coverage mask of a pattern (1 where any instance covers the pixel centre).
std::vector<std::uint8_t> render_mask(const Pattern& pattern, const ShapeSet& shapes, RasterScratch& scratch);

// z computed the slow, obvious way from a mask, in double from the float guide: for tests and
// reports (it differs from mean_abs by at most half a guide unit, 1/131070).
double mean_abs_difference(const Image& guide, const std::vector<std::uint8_t>& mask);

// z_LB = mean over pixels of min(G, 1 - G), from the float guide.
double binary_lower_bound(const Image& guide);

}  // namespace lp
