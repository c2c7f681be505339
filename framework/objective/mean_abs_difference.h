#pragma once
// The paper's goal function z = sum |V(I) - V(I')| / N, for a binary white-on-black render I'.
//
// Since I' is 0 or 1, |G - M| = G where M = 0 and 1 - G where M = 1, so
//   z = (sum G + sum over covered pixels of (1 - 2G)) / N.
// evaluate() therefore never builds the image: it walks the spans the instances cover, adds
// (1 - 2G) for each pixel not yet covered in this evaluation (a per-pixel epoch stamp makes
// overlaps count once), and touches nothing outside the instances.
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

class MeanAbsDifference final : public Objective {
 public:
  // `guide` is 1-channel at the render size; `shapes` are indexed by Instance::shape.
  MeanAbsDifference(const Image& guide, ShapeSet shapes);

  double evaluate(const Pattern& pattern, Scratch& scratch) const override;
  int width() const override { return width_; }
  int height() const override { return height_; }

  const ShapeSet& shapes() const { return shapes_; }
  const Image& guide() const { return guide_; }

 private:
  Image guide_;
  ShapeSet shapes_;
  std::vector<float> weight_;  // 1 - 2G per pixel
  double sum_guide_ = 0.0;
  int width_ = 0, height_ = 0;
};

// Renders the binary coverage mask of a pattern (1 where any instance covers the pixel centre).
std::vector<std::uint8_t> render_mask(const Pattern& pattern, const ShapeSet& shapes, RasterScratch& scratch);

// z computed the slow, obvious way from a mask: for tests and for reports.
double mean_abs_difference(const Image& guide, const std::vector<std::uint8_t>& mask);

}  // namespace lp
