#include "framework/animate/in_motion_objective.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_state.h"
#include "framework/animate/motion_drift_estimate.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

using in_motion_detail::change_keys;
using in_motion_detail::in_motion_scratch;
using in_motion_detail::InMotionScratch;
using in_motion_detail::InMotionState;

namespace {

constexpr std::uint64_t kSampleStream = 7;  // Purpose::Animate kind of the stratified draws

// Ids as Motion keys them: Pattern::has_ids, else the index.
Instance with_id(const Pattern& p, std::size_t i) {
  Instance in = p.instances[i];
  if (!p.has_ids) in.id = i;
  return in;
}

}  // namespace

std::vector<long long> in_motion_times(int frames, long long loop, InMotionObjective::Sampling sampling,
                                       std::uint64_t seed) {
  std::vector<long long> t(static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    const long long lo = k * loop / frames, hi = (k + 1) * loop / frames;  // spans of equal length (+-1)
    if (sampling == InMotionObjective::Sampling::Even) t[k] = lo;
    else {
      Stream s(seed, static_cast<std::uint64_t>(k), 0, Purpose::Animate, kSampleStream);
      t[k] = lo + s.below(static_cast<std::uint32_t>(hi - lo));
    }
  }
  return t;
}

ObjectiveConfig frame_objective(const ObjectiveConfig& c) {
  if (c.type != "in_motion") return c;
  const Json& block = c.block;
  const Json base = block.contains("base") ? block["base"] : Json::object({{"type", kDefaultObjective}});
  return read_objective(base, c.source, c.pointer + "/base");
}

std::vector<ObjectiveConfig> InMotionObjective::nested_objectives(const ObjectiveConfig& config) {
  return {frame_objective(config)};
}

void InMotionObjective::Options::validate(const std::string& source, const std::string& pointer) const {
  if (frames > loop)
    fail_input(source, pointer + "/frames = " + std::to_string(frames) + ": must be at most the loop's " +
                           std::to_string(loop) + " frames (" + pointer + "/loop)");
}

std::unique_ptr<Objective> InMotionObjective::make(const Image& guide, ShapeSet shapes, const Options& o,
                                                   const ObjectiveConfig& c) {
  const std::string& source = c.source;
  // No block means the default motion; anything but an object is an error, not "no block".
  if (!c.animation.is_null() && !c.animation.is_object())
    fail_input(source, "/animation: must be an object (the motion in_motion scores)");
  const AnimationOptions motion =
      parse_animation_options(c.animation.is_object() ? &c.animation : nullptr, source, c.seed);
  if (!motion.loop)
    fail_input(source,
               "/animation/loop = false: in_motion scores the looping motion animate plays; remove it or use another "
               "objective");
  // T base states of about what optimize's one costs per pixel, and the motion's tables.
  const std::uint64_t pixels = static_cast<std::uint64_t>(guide.width) * static_cast<std::uint64_t>(guide.height);
  const MotionGroups groups = guide_groups(guide, motion);
  const std::uint64_t states = static_cast<std::uint64_t>(o.frames) + (o.rest_weight > 0.0 ? 1 : 0);
  const std::uint64_t bytes =
      states * pixels * kOptimizeBytesPerPixel + IdentityMotion::table_bytes(groups.centres.size(), motion, o.loop);
  check_memory(
      bytes, source,
      c.pointer + "/frames = " + std::to_string(o.frames) + ": " + std::to_string(o.frames) + " frames' states",
      "to score the pattern in motion");
  ObjectiveConfig base_config = frame_objective(c);
  auto base = make_objective(base_config, guide, std::move(shapes));
  return std::make_unique<InMotionObjective>(std::move(base), groups, motion, o.loop,
                                             in_motion_times(o.frames, o.loop, o.sampling, motion.seed), o.rest_weight);
}

InMotionObjective::InMotionObjective(std::unique_ptr<Objective> base, const MotionGroups& groups,
                                     const AnimationOptions& motion, long long loop, std::vector<long long> times,
                                     double rest_weight)
    : base_(std::move(base)), groups_(groups), motion_(groups, motion, loop), times_(std::move(times)),
      rest_weight_(rest_weight) {
  if (!(rest_weight >= 0.0 && rest_weight < 1.0))
    throw std::invalid_argument("InMotionObjective: rest_weight must be in [0, 1)");
  // A frame's sum is at most the base's divisor (its z <= 1): T of them fit int64 below 2^62, which
  // any render the readers allow meets (16384^2 pixels x 2^24 density units x 1024 frames = 2^62).
  const double frames = static_cast<double>(times_.size());
  exact_ = base_->exact_sums() && frames * base_->z_divisor() <= 0x1p62;
  // Rounded where T x divisor passes 2^53, but one fixed function of the integer sum all the same.
  sum_divisor_ = exact_ ? frames * base_->z_divisor() : frames;
}

// One formula for every way in, so evaluate(), make_reference() and the changes agree bit for bit:
// the frames' integer sums divided once (exact_), else the sum of their z over T.
double InMotionObjective::frames_mean(std::int64_t sum, double z_sum) const {
  return exact_ ? std::clamp(static_cast<double>(sum) / sum_divisor_, 0.0, 1.0) : z_sum / sum_divisor_;
}

double InMotionObjective::frames_mean(const in_motion_detail::InMotionState& st) const {
  std::int64_t sum = 0;
  double z_sum = 0.0;
  for (const auto& f : st.frames) {
    if (exact_) sum += base_->reference_sum(*f);
    else z_sum += f->z;
  }
  return frames_mean(sum, z_sum);
}

double InMotionObjective::z_divisor() const {
  return exact_ && rest_weight_ == 0.0 && sum_divisor_ <= 0x1p53 ? sum_divisor_ : 0.0;
}

// With no weight exactly the frames' mean.
double InMotionObjective::blend(double mean, double rest_z) const {
  return rest_weight_ > 0.0 ? (1.0 - rest_weight_) * mean + rest_weight_ * rest_z : mean;
}

std::unique_ptr<ObjectiveScratch> InMotionObjective::make_scratch() const {
  auto s = std::make_unique<InMotionScratch>();
  s->base = base_->make_scratch();
  return s;
}

void InMotionObjective::pose(const Pattern& p, std::size_t k, Pattern& out) const {
  out = p;
  for (std::size_t i = 0; i < p.instances.size(); ++i) {
    const Instance in = with_id(p, i);
    motion_.pose(p.instances[i], motion_.key(in), times_[k], out.instances[i]);
  }
}

double InMotionObjective::evaluate(const Pattern& p, ObjectiveScratch& scratch) const {
  InMotionScratch& s = in_motion_scratch(scratch);
  s.keys.resize(p.instances.size());
  for (std::size_t i = 0; i < p.instances.size(); ++i) s.keys[i] = motion_.key(with_id(p, i));
  s.posed = p;
  std::int64_t sum = 0;
  double z_sum = 0.0;
  for (std::size_t k = 0; k < times_.size(); ++k) {
    for (std::size_t i = 0; i < p.instances.size(); ++i)
      motion_.pose(p.instances[i], s.keys[i], times_[k], s.posed.instances[i]);
    if (exact_) sum += base_->evaluate_sum(s.posed, *s.base);
    else z_sum += base_->evaluate(s.posed, *s.base);
  }
  return blend(frames_mean(sum, z_sum), rest_weight_ > 0.0 ? base_->evaluate(p, *s.base) : 0.0);
}

std::vector<double> InMotionObjective::frame_z(const Pattern& p) const {
  std::vector<double> z;
  Pattern posed;
  auto scratch = base_->make_scratch();
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pose(p, k, posed);
    z.push_back(base_->evaluate(posed, *scratch));
  }
  return z;
}

std::unique_ptr<ReferenceState> InMotionObjective::make_reference(const Pattern& reference,
                                                                  ObjectiveScratch& scratch) const {
  InMotionScratch& s = in_motion_scratch(scratch);
  auto st = std::make_unique<InMotionState>();
  s.keys.resize(reference.instances.size());
  for (std::size_t i = 0; i < reference.instances.size(); ++i) s.keys[i] = motion_.key(with_id(reference, i));
  // The frames' states are independent: made in parallel (the loop makes a new reference in its
  // serial step after a large accepted change), summed in frame order after.
  const std::size_t frames = times_.size();
  st->frames.resize(frames);
  st->posed.assign(frames, reference);
  tbb::parallel_for(std::size_t{0}, frames + (rest_weight_ > 0.0 ? 1 : 0), [&](std::size_t k) {
    ObjectiveScratch& base_scratch = *frame_scratch(*st).base;
    if (k == frames) {
      st->rest = base_->make_reference(reference, base_scratch);
      return;
    }
    Pattern& posed = st->posed[k];
    for (std::size_t i = 0; i < reference.instances.size(); ++i)
      motion_.pose(reference.instances[i], s.keys[i], times_[k], posed.instances[i]);
    st->frames[k] = base_->make_reference(posed, base_scratch);
  });
  st->z = blend(frames_mean(*st), st->rest ? st->rest->z : 0.0);
  st->next_id = next_instance_id(reference);
  return st;
}

// The calling thread's working memory for moving or making one of `st`'s frames.
in_motion_detail::FrameApplyScratch& InMotionObjective::frame_scratch(ReferenceState& state) const {
  auto& w = static_cast<InMotionState&>(state).apply_scratch.local();
  if (!w) {
    w = std::make_unique<in_motion_detail::FrameApplyScratch>();
    w->base = base_->make_scratch();
  }
  return *w;
}

// The change posed at frame k: `keys` are its new instances' (change_keys), replacements first.
void InMotionObjective::pose_change(const ChangeSet& change, std::size_t k, ChangeSet& out,
                                    const std::vector<MotionKey>& keys) const {
  const long long t = times_[k];
  out.removed = change.removed;
  out.replaced.resize(change.replaced.size());
  out.added.resize(change.added.size());
  for (std::size_t j = 0; j < change.replaced.size(); ++j) {
    out.replaced[j].first = change.replaced[j].first;
    motion_.pose(change.replaced[j].second, keys[j], t, out.replaced[j].second);
  }
  for (std::size_t j = 0; j < change.added.size(); ++j)
    motion_.pose(change.added[j], keys[change.replaced.size() + j], t, out.added[j]);
}

void in_motion_detail::change_keys(const IdentityMotion& m, const Pattern& reference, const ChangeSet& c,
                                   std::uint64_t first_new_id, std::vector<MotionKey>& keys) {
  keys.clear();
  for (const auto& [index, value] : c.replaced) {
    Instance in = value;
    in.id = reference.instances[static_cast<std::size_t>(index)].id;
    keys.push_back(m.key(in));
  }
  for (std::size_t j = 0; j < c.added.size(); ++j) {
    Instance in = c.added[j];
    in.id = first_new_id + j;
    keys.push_back(m.key(in));
  }
}

double InMotionObjective::evaluate_change(const ReferenceState& state, const Pattern& reference,
                                          const ChangeSet& change, ObjectiveScratch& scratch,
                                          Footprint* touched) const {
  const auto& st = static_cast<const InMotionState&>(state);
  InMotionScratch& s = in_motion_scratch(scratch);
  if (!reference.has_ids) {
    // Keyed by index, a removal moves every later instance: the changed pattern is scored whole.
    Pattern changed;
    lp::apply_change(reference, change, changed);
    if (touched) *touched = {0, 0, width(), height()};
    return evaluate(changed, scratch);
  }
  change_keys(motion_, reference, change, st.next_id, s.keys);
  std::int64_t sum = 0;
  double z_sum = 0.0;
  Footprint all;
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pose_change(change, k, s.change, s.keys);
    Footprint f;
    Footprint* const fk = touched ? &f : nullptr;
    if (exact_) sum += base_->evaluate_change_sum(*st.frames[k], st.posed[k], s.change, *s.base, fk);
    else z_sum += base_->evaluate_change(*st.frames[k], st.posed[k], s.change, *s.base, fk);
    all.unite(f);
  }
  double rest_z = 0.0;
  if (st.rest) {
    Footprint f;
    rest_z = base_->evaluate_change(*st.rest, reference, change, *s.base, touched ? &f : nullptr);
    all.unite(f);
  }
  if (touched) *touched = all;
  return blend(frames_mean(sum, z_sum), rest_z);
}

void InMotionObjective::apply_change(ReferenceState& state, const Pattern& reference, const ChangeSet& change,
                                     ObjectiveScratch& scratch) const {
  auto& st = static_cast<InMotionState&>(state);
  InMotionScratch& s = in_motion_scratch(scratch);
  if (!reference.has_ids) {
    Pattern changed;
    lp::apply_change(reference, change, changed);
    auto fresh = make_reference(changed, scratch);
    st = std::move(static_cast<InMotionState&>(*fresh));
    return;
  }
  change_keys(motion_, reference, change, st.next_id, s.keys);
  // The frames' states are independent: moved in parallel (an accepted change is the loop's
  // serial step, T base applies long), summed in frame order after.
  const std::size_t frames = times_.size(), states = frames + (st.rest ? 1 : 0);
  tbb::parallel_for(std::size_t{0}, states, [&](std::size_t k) {
    in_motion_detail::FrameApplyScratch& w = frame_scratch(st);
    if (k == frames) {
      base_->apply_change(*st.rest, reference, change, *w.base);
      return;
    }
    pose_change(change, k, w.change, s.keys);
    base_->apply_change(*st.frames[k], st.posed[k], w.change, *w.base);
    lp::apply_change(st.posed[k], w.change);
  });
  st.z = blend(frames_mean(st), st.rest ? st.rest->z : 0.0);
  // Additions take the ids above every other; a removal may take away the highest.
  st.next_id = change.removed.empty() ? st.next_id + change.added.size() : next_instance_id(st.posed.front());
}

void InMotionObjective::cell_indices(const Pattern& pattern, int cell_size, double instance_cell_factor,
                                     ObjectiveScratch& scratch, CellIndices& out) const {
  base_->cell_indices(pattern, cell_size, instance_cell_factor, *in_motion_scratch(scratch).base, out);
}

const ResidualTiles* InMotionObjective::residual_tiles(const ReferenceState& state) const {
  const auto& st = static_cast<const InMotionState&>(state);
  return st.frames.empty() ? nullptr : base_->residual_tiles(*st.frames.front());
}

QualityReference InMotionObjective::quality_reference() const {
  std::call_once(estimate_once_, [&] { estimate_ = drift_estimate(); });
  return estimate_;
}

QualityReference InMotionObjective::drift_estimate() const {
  const QualityReference base = base_->quality_reference();
  QualityReference est{std::numeric_limits<double>::quiet_NaN(), "z_est", false, "an estimate, not a bound"};
  std::vector<std::uint8_t> all_blurred;  // density without crisp pixels
  DriftTarget target{width(), height()};
  if (const auto* m = dynamic_cast<const MeanAbsDifference*>(base_.get())) {
    target.values = &m->guide_units();
    target.unit = kGuideUnit;
  } else if (const auto* d = dynamic_cast<const DensityObjective*>(base_.get())) {
    target.values = &d->target();
    target.unit = static_cast<double>(kDensityUnit);
    if (d->crisp().empty()) all_blurred.assign(static_cast<std::size_t>(width()) * height(), 0);
    target.binary = d->crisp().empty() ? &all_blurred : &d->crisp();
  }
  if (!std::isfinite(base.value) || !target.values || groups_.centres.empty()) return est;
  // Each group's offset in each sampled frame, to whole pixels; and no motion, for the still.
  std::vector<std::vector<std::array<int, 2>>> shifts(groups_.centres.size()), still(groups_.centres.size());
  for (std::size_t g = 0; g < shifts.size(); ++g)
    for (long long t : times_) {
      const auto o = motion_.group_offset(static_cast<int>(g), t);
      shifts[g].push_back({static_cast<int>(std::lrint(o[0])), static_cast<int>(std::lrint(o[1]))});
      still[g].push_back({0, 0});
    }
  // A pixel moves with its likeliest group (the paper draws an instance's from its memberships),
  // found once for both passes.
  std::vector<int> likeliest(static_cast<std::size_t>(width()) * height());
  std::vector<double> row;
  for (int y = 0; y < height(); ++y)
    for (int x = 0; x < width(); ++x) {
      fcm_memberships({x + 0.5, y + 0.5}, groups_.centres, groups_.fuzzifier, row);
      likeliest[static_cast<std::size_t>(y) * width() + x] =
          static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
    }
  const auto group_of = [&](int x, int y) { return likeliest[static_cast<std::size_t>(y) * width() + x]; };
  const double moving = motion_drift_cost(target, group_of, shifts);
  const double resting = motion_drift_cost(target, group_of, still);
  // At rest the pattern pays no drift: the weight w scores it (1 - w) of the frames' drift.
  est.value = base.value + (1.0 - rest_weight_) * (moving - resting);
  char kind[96] = "an estimate, not a bound; no bound is proven";
  if (std::isfinite(lower_bound()))
    std::snprintf(kind, sizeof kind, "an estimate, not a bound; proven: z_LB = %.6f", lower_bound());
  est.kind = kind;
  return est;
}

}  // namespace lp
