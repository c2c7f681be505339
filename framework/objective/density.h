#pragma once
// density: z on blurred render and guide, {"objective": {"type": "density", "sigma": 2}}.
//
//   sigma   2.0   standard deviation of the Gaussian both images are blurred with, pixels,
//                 in (0, 64]
//
// z = mean over pixels of |B * G - B * I'|, B the Gaussian, I' the binary render, pixels outside
// the frame black. Under mean_abs a grey below 0.5 is best left empty and one above 0.5 filled;
// blurred, a grey area is best filled at a density matching its grey, so patterns dither.
//
// Exact integer arithmetic, so the same pattern always scores the same bits: the Gaussian is
// sampled at 2r + 1 taps (r = ceil(3 sigma)) rounded to integers summing to 4096, applied along
// rows then columns, so a blurred render is an integer in units of 2^-24; the blurred guide is
// the guide in 1/65535 units (guide_units.h) blurred by the same taps and rounded to 2^-24.
// R = B * G - B * I' for the cell heuristics. No lower bound is known (NaN).
#include <cstdint>
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

inline constexpr std::int32_t kDensityTapSum = 4096;           // one pass's taps sum to this
inline constexpr std::int64_t kDensityUnit = std::int64_t{1} << 24;  // blurred values: 2^-24 of full light

// The integer taps for `sigma`, 2r + 1 of them, symmetric, summing to kDensityTapSum.
std::vector<std::int32_t> density_taps(double sigma);

class DensityObjective final : public Objective {
 public:
  static constexpr double kDefaultSigma = 2.0;
  static constexpr double kMaxSigma = 64.0;

  DensityObjective(const Image& guide, ShapeSet shapes, double sigma);

  std::string name() const override { return "density"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::unique_ptr<ObjectiveScratch> make_scratch() const override;
  using Objective::evaluate;
  double evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const override;
  double lower_bound() const override;

  bool has_residual() const override { return true; }
  void cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor, ObjectiveScratch& scratch,
                    CellIndices& out) const override;

  double sigma() const { return sigma_; }
  const std::vector<std::int32_t>& taps() const { return taps_; }
  // The blurred guide, in kDensityUnit units, row-major.
  const std::vector<std::int64_t>& target() const { return target_; }

 private:
  // Blurs the binary render of `pattern` into the scratch's `blurred` (kDensityUnit units).
  void blur_render(const Pattern& pattern, ObjectiveScratch& scratch) const;

  ShapeSet shapes_;
  double sigma_;
  std::vector<std::int32_t> taps_;
  std::vector<std::int64_t> target_;
  int width_ = 0, height_ = 0;
};

}  // namespace lp
