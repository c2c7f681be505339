#pragma once
// What a search minimises (the interface alone; implementations: mean_abs_difference.h,
// density.h; made by name in objective_registry.h).
//
// An objective is const once made, so one instance serves every thread; per-thread working
// memory is an ObjectiveScratch the objective makes for itself. Three capabilities beyond
// evaluate(), each optional:
// - Incremental evaluation: a ReferenceState records the current reference solution (for
//   mean_abs, a per-pixel coverage count), and evaluate_change() scores the reference with a
//   ChangeSet applied in time proportional to the changed instances' pixels. It must equal
//   evaluate() of the changed pattern exactly (bit for bit), so a strategy may pick either path
//   per candidate without changing its results.
// - A difference image R = target - render (the paper's Section 4.1), read by the heuristics as
//   cell indices g = mean R over cells, and as residual tiles kept up to date in the state.
// - A lower bound: the best value any binary render can reach (z_LB), for reporting z / z_LB;
//   and, more generally, a quality reference: that bound, or where none is known some other
//   value a user can read z against, named for what it is.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "framework/objective/change_set.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct CellIndices;
struct ResidualTiles;

class ObjectiveScratch {
 public:
  virtual ~ObjectiveScratch() = default;
};

// The objective's record of one reference pattern. `z` is that pattern's value.
class ReferenceState {
 public:
  virtual ~ReferenceState() = default;
  double z = 0.0;
};

// The pixels a change may touch: the union of its instances' pixel bounds, [x0, x1) x [y0, y1).
struct Footprint {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  bool intersects(const Footprint& o) const {
    return !empty() && !o.empty() && x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  void unite(const Footprint& o) {
    if (o.empty()) return;
    if (empty()) {
      *this = o;
      return;
    }
    x0 = x0 < o.x0 ? x0 : o.x0, y0 = y0 < o.y0 ? y0 : o.y0;
    x1 = x1 > o.x1 ? x1 : o.x1, y1 = y1 > o.y1 ? y1 : o.y1;
  }
};

// What reports read z against, as z / value, and call `label`: a proven lower bound on every
// binary render (proven; mean_abs's "z_LB") or, where none is known, the z of the best binary
// image the objective's own search finds ("z_ht" for density's halftone: a value reached, so
// z / z_ht below 1 is possible), or an estimate (in_motion's "z_est"). NaN: none.
struct QualityReference {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string label = "z_LB";
  bool proven = true;
  // What an unproven value is, as the progress line says it.
  std::string kind = "reached, not a bound";
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual std::string name() const = 0;  // its registry type, e.g. "mean_abs"
  virtual int width() const = 0;
  virtual int height() const = 0;

  virtual std::unique_ptr<ObjectiveScratch> make_scratch() const = 0;
  // Lower is better, in [0, 1]. `scratch` is this objective's, used by one thread at a time.
  virtual double evaluate(const Pattern& pattern, ObjectiveScratch& scratch) const = 0;
  // evaluate() with a scratch of its own: for one-off scores, not for loops.
  double evaluate(const Pattern& pattern) const { return evaluate(pattern, *make_scratch()); }

  // The lowest value any binary render can reach; NaN when the objective cannot say.
  virtual double lower_bound() const = 0;
  // What z is reported against (the run file, the progress line, the studio, the tables): by
  // default the lower bound, as z_LB. May take a moment on first use (density's halftone search);
  // safe to call from several threads.
  virtual QualityReference quality_reference() const { return {lower_bound(), "z_LB", true, ""}; }
  // D where every z this objective returns is double(S) / D for an integer S it summed (its
  // units times the pixel count), so the run file can store S exactly in an int64 and readers
  // recover z bit for bit; 0 when z is not such a quotient (in_motion's mean over frames).
  virtual double z_divisor() const { return 0.0; }
  // Where z of a binary render r is (C + sum over covered pixels p of w_p) / z_divisor(), pixel by
  // pixel and unblurred, those w (row-major, then any padding), else null: a pixel that turns on
  // or off between two frames then costs them |w_p| more than its better value would, which is
  // what the flicker bound reads (framework/animate/flicker_bound.h). mean_abs: w = U - 2G.
  virtual const std::vector<std::int32_t>* binary_pixel_weights() const { return nullptr; }
  // -- Exact sums (optional: exact_sums() false means none of these three is called). They return
  // the integer S of the value evaluate(), a state's z or evaluate_change() gives (z = S /
  // z_divisor(), clamped to [0, 1], so 0 <= S <= z_divisor()), for a caller that sums several z
  // (in_motion's frames): summed as integers and divided once, they do not depend on the order of
  // summing, and a change whose effect is zero sums to exactly the reference's S.
  virtual bool exact_sums() const { return false; }
  virtual std::int64_t evaluate_sum(const Pattern& pattern, ObjectiveScratch& scratch) const;
  virtual std::int64_t reference_sum(const ReferenceState& state) const;
  virtual std::int64_t evaluate_change_sum(const ReferenceState& state, const Pattern& reference,
                                           const ChangeSet& change, ObjectiveScratch& scratch,
                                           Footprint* touched = nullptr) const;

  // -- Incremental evaluation (optional: supports_changes() false means none of these is called).
  virtual bool supports_changes() const { return false; }
  virtual std::unique_ptr<ReferenceState> make_reference(const Pattern& reference, ObjectiveScratch& scratch) const;
  // z of apply_change(reference, change), reading `state` (which records `reference`) without
  // changing it: many threads call this at once on one state. `touched`, if given, receives the
  // change's footprint.
  virtual double evaluate_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                                 ObjectiveScratch& scratch, Footprint* touched = nullptr) const;
  // Moves `state` from `reference` to apply_change(reference, change); state.z becomes its value.
  virtual void apply_change(ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                            ObjectiveScratch& scratch) const;
  // -- Screening (optional, with incremental evaluation). screen_change() is evaluate_change()'s
  // value where that is below the state's z; elsewhere it may instead return any v with
  // state.z <= v <= evaluate_change() (a lower bound on the change's z that proves it does not
  // lower z), found for less. A loop that takes only changes lowering z (local_search's) can score
  // every candidate so without changing one bit of its path; only rejected candidates' recorded z
  // become those bounds. screens_changes() false: screen_change() is evaluate_change().
  virtual bool screens_changes() const { return false; }
  // Called by a loop that screens, serially, on each state it will screen against before it does:
  // the objective may then keep in `state` what screening reads (density: the lift), which
  // apply_change() keeps up to date. Objectives and loops that do not screen pay nothing for it.
  virtual void prepare_screening(ReferenceState& /*state*/, ObjectiveScratch& /*scratch*/) const {}
  virtual double screen_change(const ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                               ObjectiveScratch& scratch, Footprint* touched = nullptr) const {
    return evaluate_change(state, reference, change, scratch, touched);
  }
  // Whether changes with disjoint footprints (evaluate_change()'s `touched`) and no instance in
  // common change z together by the sum of what each changes alone, as every sum over pixels does.
  // Where they do not, the loop scores each change it takes beside the best again, on the state
  // the changes taken before it left.
  virtual bool disjoint_changes_add() const { return true; }

  // -- The difference image R (optional).
  virtual bool has_residual() const { return false; }
  // The paper's cell indices of `pattern`: g = mean of R over each cell of a lattice of
  // cell_size squares and over each instance's cell (a square of side scale x
  // instance_cell_factor); see difference_map.h.
  virtual void cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor,
                            ObjectiveScratch& scratch, CellIndices& out) const;
  // Sums of R over fixed tiles of the image, kept up to date by apply_change(); nullptr if none.
  virtual const ResidualTiles* residual_tiles(const ReferenceState& /*state*/) const { return nullptr; }
};

}  // namespace lp
