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

using in_motion_detail::append_sampled;
using in_motion_detail::change_keys;
using in_motion_detail::follow_keys;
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
  const bool term = o.motion_weight > 0.0;
  const std::uint64_t planes =
      term ? VisibleMotionTerm::plane_bytes(static_cast<std::size_t>(o.frames), guide.width, guide.height) : 0;
  const std::uint64_t bytes = states * pixels * kOptimizeBytesPerPixel + planes +
                              IdentityMotion::table_bytes(groups.centres.size(), motion, o.loop);
  std::string what = c.pointer + "/frames = " + std::to_string(o.frames) + ": " + std::to_string(o.frames);
  what += " frames' states";
  if (term) what += " and their visible motion's coverage planes (" + c.pointer + "/motion_weight)";
  check_memory(bytes, source, what, "to score the pattern in motion");
  std::shared_ptr<const VisibleMotionTerm> motion_term;
  if (term)
    motion_term =
        std::make_shared<VisibleMotionTerm>(shapes, guide.width, guide.height, o.motion_weight, o.motion_floor);
  ObjectiveConfig base_config = frame_objective(c);
  auto base = make_objective(base_config, guide, std::move(shapes));
  return std::make_unique<InMotionObjective>(std::move(base), groups, motion, o.loop,
                                             in_motion_times(o.frames, o.loop, o.sampling, motion.seed), o.rest_weight,
                                             std::move(motion_term));
}

InMotionObjective::InMotionObjective(std::unique_ptr<Objective> base, const MotionGroups& groups,
                                     const AnimationOptions& motion, long long loop, std::vector<long long> times,
                                     double rest_weight, std::shared_ptr<const VisibleMotionTerm> motion_term)
    : base_(std::move(base)), groups_(groups), motion_(groups, motion, loop), times_(std::move(times)),
      rest_weight_(rest_weight), term_(std::move(motion_term)) {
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
  return exact_ && rest_weight_ == 0.0 && !term_ && sum_divisor_ <= 0x1p53 ? sum_divisor_ : 0.0;
}

double InMotionObjective::with_motion(double blended, std::int64_t changed_sum) const {
  return term_ ? blended + term_->penalty(changed_sum, times_.size()) : blended;
}

std::int64_t InMotionObjective::changed_sum(const in_motion_detail::InMotionState& st) const {
  std::int64_t sum = 0;
  for (const auto& pair : st.pairs) sum += pair.changed;
  return sum;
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

void InMotionObjective::keys_of(const Pattern& p, std::vector<MotionKey>& keys) const {
  keys.resize(p.instances.size());
  for (std::size_t i = 0; i < p.instances.size(); ++i) keys[i] = motion_.key(with_id(p, i));
}

void InMotionObjective::pose(const Pattern& p, std::size_t k, Pattern& out) const {
  std::vector<MotionKey> keys;
  keys_of(p, keys);
  out = p;
  pose_at(p, keys, times_[k], out);
}

// `out` holds p's instances (a copy of p) before the first call.
void InMotionObjective::pose_at(const Pattern& p, const std::vector<MotionKey>& keys, long long t, Pattern& out) const {
  for (std::size_t i = 0; i < p.instances.size(); ++i) motion_.pose(p.instances[i], keys[i], t, out.instances[i]);
}

double InMotionObjective::evaluate(const Pattern& p, ObjectiveScratch& scratch) const {
  InMotionScratch& s = in_motion_scratch(scratch);
  keys_of(p, s.keys);
  s.posed = p;
  if (term_) s.posed_next = p;
  std::int64_t sum = 0, changed = 0;
  double z_sum = 0.0;
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pose_at(p, s.keys, times_[k], s.posed);
    if (exact_) sum += base_->evaluate_sum(s.posed, *s.base);
    else z_sum += base_->evaluate(s.posed, *s.base);
    if (!term_) continue;
    pose_at(p, s.keys, next_time(k), s.posed_next);
    changed += term_->changed_pixels(s.posed, s.posed_next, s.motion.raster);
  }
  return with_motion(blend(frames_mean(sum, z_sum), rest_weight_ > 0.0 ? base_->evaluate(p, *s.base) : 0.0), changed);
}

std::vector<double> InMotionObjective::pair_motion(const Pattern& p) const {
  std::vector<double> m;
  if (!term_) return m;
  std::vector<MotionKey> keys;
  keys_of(p, keys);
  Pattern now = p, next = p;
  RasterScratch raster;
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pose_at(p, keys, times_[k], now);
    pose_at(p, keys, next_time(k), next);
    m.push_back(term_->fraction(term_->changed_pixels(now, next, raster)));
  }
  return m;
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
  keys_of(reference, s.keys);
  // The frames' states are independent: made in parallel (the loop makes a new reference in its
  // serial step after a large accepted change), summed in frame order after.
  const std::size_t frames = times_.size();
  st->frames.resize(frames);
  st->posed.assign(frames, reference);
  if (term_) {
    st->posed_next.assign(frames, reference);
    st->pairs.resize(frames);
  }
  tbb::parallel_for(std::size_t{0}, frames + (rest_weight_ > 0.0 ? 1 : 0), [&](std::size_t k) {
    ObjectiveScratch& base_scratch = *frame_scratch(*st).base;
    if (k == frames) {
      st->rest = base_->make_reference(reference, base_scratch);
      return;
    }
    Pattern& posed = st->posed[k];
    pose_at(reference, s.keys, times_[k], posed);
    st->frames[k] = base_->make_reference(posed, base_scratch);
    if (!term_) return;
    pose_at(reference, s.keys, next_time(k), st->posed_next[k]);
    term_->build(posed, st->posed_next[k], st->pairs[k], frame_scratch(*st).motion);
  });
  st->z = with_motion(blend(frames_mean(*st), st->rest ? st->rest->z : 0.0), changed_sum(*st));
  st->next_id = next_instance_id(reference);
  st->keys = s.keys;
  st->group_draws.resize(reference.instances.size());
  for (std::size_t i = 0; i < reference.instances.size(); ++i) {
    st->group_draws[i] = motion_.id_draws(with_id(reference, i).id).group_draw;
    append_sampled(motion_, st->keys[i], times_, *st);
  }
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

// The change posed at frame t: `rows` are its new instances' (change_rows), replacements first;
// `out` holds a copy of `change` (pose_moved_fields() writes only what the motion moves).
void InMotionObjective::pose_change(const ChangeSet& change, long long t, ChangeSet& out,
                                    const std::vector<IdentityMotion::Rows>& rows) const {
  for (std::size_t j = 0; j < change.replaced.size(); ++j)
    motion_.pose_moved_fields(change.replaced[j].second, rows[j], t, out.replaced[j].second);
  for (std::size_t j = 0; j < change.added.size(); ++j)
    motion_.pose_moved_fields(change.added[j], rows[change.replaced.size() + j], t, out.added[j]);
}

// pose_change() at the sampled frame k, a replacement's offset from st.sampled.
void InMotionObjective::pose_sampled(const InMotionState& st, const ChangeSet& change, std::size_t k, ChangeSet& out,
                                     const std::vector<IdentityMotion::Rows>& rows) const {
  const std::size_t frames = times_.size();
  const auto t = static_cast<std::size_t>(times_[k]);
  for (std::size_t j = 0; j < change.replaced.size(); ++j)
    IdentityMotion::pose_from(change.replaced[j].second, rows[j].group[t],
                              st.sampled[static_cast<std::size_t>(change.replaced[j].first) * frames + k],
                              out.replaced[j].second);
  for (std::size_t j = 0; j < change.added.size(); ++j)
    motion_.pose_moved_fields(change.added[j], rows[change.replaced.size() + j], times_[k], out.added[j]);
}

void InMotionObjective::change_rows(const InMotionState& st, const Pattern& reference, const ChangeSet& change,
                                    InMotionScratch& s) const {
  change_keys(motion_, st, reference, change, s.keys);
  s.rows.resize(s.keys.size());
  for (std::size_t j = 0; j < s.keys.size(); ++j) s.rows[j] = motion_.rows(s.keys[j]);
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
  change_rows(st, reference, change, s);
  std::int64_t sum = 0, changed = 0;
  double z_sum = 0.0;
  Footprint all;
  s.change = change;  // copied once, posed in each frame
  if (term_) s.next_change = change;
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pose_sampled(st, change, k, s.change, s.rows);
    Footprint f;
    Footprint* const fk = touched ? &f : nullptr;
    if (exact_) sum += base_->evaluate_change_sum(*st.frames[k], st.posed[k], s.change, *s.base, fk);
    else z_sum += base_->evaluate_change(*st.frames[k], st.posed[k], s.change, *s.base, fk);
    all.unite(f);
    if (!term_) continue;
    pose_change(change, next_time(k), s.next_change, s.rows);
    changed += st.pairs[k].changed + term_->change_delta(st.pairs[k], st.posed[k], s.change, st.posed_next[k],
                                                         s.next_change, s.motion, touched ? &all : nullptr);
  }
  double rest_z = 0.0;
  if (st.rest) {
    Footprint f;
    rest_z = base_->evaluate_change(*st.rest, reference, change, *s.base, touched ? &f : nullptr);
    all.unite(f);
  }
  if (touched) *touched = all;
  return with_motion(blend(frames_mean(sum, z_sum), rest_z), changed);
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
  change_rows(st, reference, change, s);
  // The frames' states are independent: moved in parallel (an accepted change is the loop's
  // serial step, T base applies long), summed in frame order after.
  const std::size_t frames = times_.size(), states = frames + (st.rest ? 1 : 0);
  tbb::parallel_for(std::size_t{0}, states, [&](std::size_t k) {
    in_motion_detail::FrameApplyScratch& w = frame_scratch(st);
    if (k == frames) {
      base_->apply_change(*st.rest, reference, change, *w.base);
      return;
    }
    w.change = change;
    pose_sampled(st, change, k, w.change, s.rows);
    base_->apply_change(*st.frames[k], st.posed[k], w.change, *w.base);
    if (term_) {
      w.next_change = change;
      pose_change(change, next_time(k), w.next_change, s.rows);
      term_->apply(st.pairs[k], st.posed[k], w.change, st.posed_next[k], w.next_change, w.motion);
      lp::apply_change(st.posed_next[k], w.next_change);
    }
    lp::apply_change(st.posed[k], w.change);
  });
  st.z = with_motion(blend(frames_mean(st), st.rest ? st.rest->z : 0.0), changed_sum(st));
  follow_keys(motion_, change, s.keys, times_, st);  // before next_id moves: additions' draws read it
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

}  // namespace lp
