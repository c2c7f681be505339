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
//
// Incremental: the reference state keeps the per-pixel coverage count and the blurred render; a
// change's flipped pixels are blurred alone (the blur is linear, so in integers the reference's
// blurred render plus the flips' equals the changed pattern's exactly) over its footprint grown by
// the taps' radius r, which is also the footprint reported: two changes whose grown footprints do
// not meet change disjoint pixels of the blurred render.
#include <cstdint>
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

struct DensityScratch;
struct DensityState;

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

  double sigma() const { return sigma_; }
  const std::vector<std::int32_t>& taps() const { return taps_; }
  // The blurred guide, in kDensityUnit units, row-major.
  const std::vector<std::int64_t>& target() const { return target_; }

 private:
  static constexpr int kDensityTile = 16;  // residual tiles' side

  // Blurs the binary render of `pattern` into the scratch's `blurred` (kDensityUnit units).
  void blur_render(const Pattern& pattern, ObjectiveScratch& scratch) const;
  // z for sum |target - blurred| (kDensityUnit units), as evaluate() computes it.
  double z_of(std::int64_t sum) const;
  // s.flip (over the footprint f) blurred into s.flip_blurred, over `grown`: f grown by the
  // taps' radius and clipped to the frame (density_incremental.cpp).
  void blur_flips(DensityScratch& s, const Footprint& f, Footprint& grown) const;

  ShapeSet shapes_;
  double sigma_;
  std::vector<std::int32_t> taps_;
  std::vector<std::int64_t> target_;
  int width_ = 0, height_ = 0;
};

}  // namespace lp
