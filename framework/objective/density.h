#pragma once
// density: z on blurred render and guide, {"objective": {"type": "density", "sigma": 2}}; its
// options: `lightplan options objective/density`.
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
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "framework/core/option_spec.h"
#include "framework/image/image.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_pair_rows.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

struct DensityScratch;
struct DensityState;

inline constexpr std::int32_t kDensityTapSum = 4096;                 // one pass's taps sum to this
inline constexpr std::int64_t kDensityUnit = std::int64_t{1} << 24;  // blurred values: 2^-24 of full light

// 1 for each pixel of the guide `g` (guide units, width x height) fewer than half of whose
// window of `radius` holds grey (in (0.05, 0.95)); empty when no pixel is.
std::vector<std::uint8_t> crisp_pixels(const std::vector<std::int32_t>& g, int width, int height, int radius);

// The integer taps for `sigma`, 2r + 1 of them, symmetric, summing to kDensityTapSum.
std::vector<std::int32_t> density_taps(double sigma);

class DensityObjective final : public Objective {
 public:
  // Below kMinSigma the taps' outer pair rounds to 0 and the blur is the identity.
  static constexpr double kMinSigma = 0.25, kMaxSigma = 64.0;

  // Where pixels are scored unblurred (density.cpp, crisp_pixels): nowhere, or where the guide
  // is locally black and white.
  enum class Edges { Blurred, Crisp };

  struct Options {
    // 3 pixels, the measured best tone at the default 512-pixel render (docs/objectives.md).
    double sigma = 3.0;
    Edges edges = Edges::Crisp;
    template <class V>
    void describe(V& v) {
      v.number("sigma", sigma, Range{kMinSigma, kMaxSigma},
               "standard deviation of the Gaussian both images are blurred with",
               {.unit = "pixels", .note = "pixels; at most a third of the render's longer side"});
      v.choice("edges", edges, {{"crisp", Edges::Crisp}, {"blurred", Edges::Blurred}},
               "\"crisp\": where fewer than half the guide's pixels within 3 sigma are grey (in (0.05, 0.95)), "
               "render and guide are compared unblurred, as mean_abs does, so black-and-white drawings keep their "
               "edges; \"blurred\": both blurred everywhere");
    }
    // A blur wider than the frame is all edge: refused, naming the field.
    void check_render(int width, int height, const std::string& source, const std::string& pointer) const;
  };

  // Blurred everywhere (edges "blurred").
  DensityObjective(const Image& guide, ShapeSet shapes, double sigma);
  DensityObjective(const Image& guide, ShapeSet shapes, const Options& o);
  // The registry's maker: on a guide crisp everywhere (a black-and-white drawing) the objective
  // is mean_abs's sum, scored by mean_abs's faster code under the name "density".
  static std::unique_ptr<Objective> make(const Image& guide, ShapeSet shapes, const Options& o);

  std::string name() const override { return "density"; }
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
  // No bound is known where pixels are blurred: the reference is the halftone's z, "z_ht".
  QualityReference quality_reference() const override;
  // z of the binary render `mask` (width x height, nonzero = lit): what evaluate() gives any
  // pattern that renders to it.
  double evaluate_mask(const std::vector<std::uint8_t>& mask) const;
  // The z of the best binary image density_halftone.cpp's search finds for this guide and sigma
  // (error diffusion, then greedy pixel flips), computed once, on first use; deterministic.
  double halftone_z() const;
  // That image (1 = lit), computed afresh.
  std::vector<std::uint8_t> halftone() const;

  bool supports_changes() const override { return true; }
  std::unique_ptr<ReferenceState> make_reference(const Pattern& reference, ObjectiveScratch& scratch) const override;
  double evaluate_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                         ObjectiveScratch& scratch, Footprint* touched = nullptr) const override;
  void apply_change(ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                    ObjectiveScratch& scratch) const override;

  // Screening: a change is first bounded by its flips and the state's lift (density_state.h), a
  // sum over the flipped pixels alone; only where that bound lets the sum fall is it blurred.
  bool screens_changes() const override { return true; }
  void prepare_screening(ReferenceState& state, ObjectiveScratch& scratch) const override;
  double screen_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                       ObjectiveScratch& scratch, Footprint* touched = nullptr) const override;

  bool has_residual() const override { return true; }
  void cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor, ObjectiveScratch& scratch,
                    CellIndices& out) const override;
  const ResidualTiles* residual_tiles(const ReferenceState& state) const override;

  double sigma() const { return sigma_; }
  const std::vector<std::int32_t>& taps() const { return taps_; }
  // The blurred guide (unblurred at crisp pixels), in kDensityUnit units, row-major.
  const std::vector<std::int32_t>& target() const { return target_; }
  // 1 where the pixel is scored unblurred; empty when none is.
  const std::vector<std::uint8_t>& crisp() const { return crisp_; }

 private:
  static constexpr int kDensityTile = 16;  // residual tiles' side

  // Blurs the binary render of `pattern` into the scratch's `blurred` (kDensityUnit units).
  void blur_render(const Pattern& pattern, ObjectiveScratch& scratch) const;
  // s.mask blurred into s.blurred (crisp pixels unblurred), and sum |target - blurred| of that.
  void blur_mask(DensityScratch& s) const;
  std::int64_t blurred_sum(const DensityScratch& s) const;
  // The halftone search (density_halftone.cpp): error diffusion into s.mask, then greedy sweeps
  // of pixel flips; s.blurred follows. Returns its sum |target - blurred|.
  std::int64_t search_halftone(DensityScratch& s) const;
  // z for sum |target - blurred| (kDensityUnit units), as evaluate() computes it.
  double z_of(std::int64_t sum) const;
  // fb grown by the taps' radius and clipped to the frame: where its flips can move the blur.
  Footprint grown_box(const Footprint& fb) const;
  // s.segments (within their bounds fb) blurred along rows into s.flip_rows as pair rows
  // (density_pair_rows.h), pixel 0 of each at fb.x0 - r; returns the pair rows' stride (int16).
  std::ptrdiff_t blur_flip_rows(DensityScratch& s, const Footprint& fb) const;
  // s.segments blurred into s.flip_blurred (rows s.stride apart) over the returned box:
  // grown_box(fb), or fb alone where all of that is crisp (density_incremental.cpp).
  Footprint blur_flips(DensityScratch& s, const Footprint& fb) const;
  // How sum |target - blurred| moves by s.segments' blur over grown (no pixel of it crisp), the
  // blurred change scored as it is made, never stored.
  std::int64_t blur_score_flips(const std::vector<std::int32_t>& blurred, DensityScratch& s, const Footprint& fb,
                                const Footprint& grown) const;
  // How the state's sum moves by s.segments (their bounds fb), exactly: the flips blurred.
  std::int64_t score_segments(const DensityState& st, DensityScratch& s, const Footprint& fb) const;
  // What the first-order bound over s.segments (bounds fb) leaves out near them: over fb grown by
  // a few pixels, sum |e - d| - |e| + sign(e) d (each term >= 0), d the flips blurred.
  std::int64_t core_correction(const DensityState& st, DensityScratch& s, const Footprint& fb) const;
  // The lift after apply_change() changed the residual's sign within `grown` (s.sign_change;
  // density_screen.cpp).
  void update_lift(DensityState& st, DensityScratch& s, const Footprint& grown) const;
  // What evaluate_change() reports as touched for a change within the instances' bounds f.
  Footprint reported_footprint(const Footprint& f) const;
  // A change scored against st, up to its flips: s.segments, *touched (if given) as
  // evaluate_change() reports it, and the flips' bounds returned (empty: nothing flips).
  Footprint find_flips(const DensityState& st, const ChangeSet& change, DensityScratch& s, Footprint* touched) const;
  // At crisp pixels, a blurred render's values replaced by the unblurred render (0 or a full unit).
  template <class Covered>
  void unblur_crisp(std::int32_t* blurred, Covered covered) const;
  std::int64_t crisp_count(const Footprint& f) const;
  bool all_crisp(const Footprint& f) const;
  bool any_crisp(const Footprint& f) const { return crisp_count(f) > 0; }

  DensityObjective(const Image& guide, ShapeSet shapes, double sigma, Edges edges);

  ShapeSet shapes_;
  double sigma_;
  std::vector<std::int32_t> taps_;
  density_kernels::SegmentBlurs segment_blurs_;  // the taps along a row over each segment length
  density_kernels::TapPairTables tap_tables_;    // the taps of every window of rows, as pmaddwd pairs
  std::vector<std::int32_t> target_;             // at most 2^24: int32, so the scoring lanes hold it
  std::vector<std::uint8_t> crisp_;
  std::vector<std::int32_t> crisp_sat_;  // summed-area table of crisp_, (width + 1) x (height + 1)
  int width_ = 0, height_ = 0;
  // halftone_z(), computed once for all copies and threads.
  struct HalftoneOnce {
    std::once_flag once;
    double z = 0.0;
  };
  std::shared_ptr<HalftoneOnce> halftone_ = std::make_shared<HalftoneOnce>();
};

}  // namespace lp
